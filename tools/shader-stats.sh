#!/usr/bin/env bash
# Register and instruction statistics of every linea shader program, compiled offline by AMD's
# ACO compiler in Mesa's RADV for RDNA2 (navi21) and GCN (vega10), with no GPU present
# (DESIGN.md section 7). Needs Debian's glslang-tools, mesa-vulkan-drivers, libvulkan-dev and
# a C compiler.
#
#   tools/shader-stats.sh [--family F]... [--program NAME]... [--dump DIR]
#
# Prints one line per program and family with the fragment (or compute) stage's VGPRs, SGPRs,
# scratch bytes, waves per SIMD and instruction count (see the header line). --dump DIR also
# writes each program's expanded GLSL and, per family, ACO's IR with its register demand before
# every instruction and the values live out of every block (NAME.FAMILY.aco.txt: where the
# registers go). Exit status 0, 1 when a program fails to compile, 3 when a tool is missing (the
# message says which).
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
shaders="$root/shaders"

families=()
only=()
dump=
while [ $# -gt 0 ]; do
  case "$1" in
    --family) families+=("$2"); shift 2 ;;
    --program) only+=("$2"); shift 2 ;;
    --dump) dump="$2"; shift 2 ;;
    -h|--help) sed -n '2,14p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "shader-stats: unknown argument $1" >&2; exit 2 ;;
  esac
done
[ ${#families[@]} -gt 0 ] || families=(navi21 vega10)

icd=/usr/share/vulkan/icd.d/radeon_icd.x86_64.json
for tool in glslangValidator cc; do
  command -v "$tool" >/dev/null || { echo "shader-stats: $tool not found (apt-get install glslang-tools gcc)" >&2; exit 3; }
done
[ -f "$icd" ] || { echo "shader-stats: $icd not found (apt-get install mesa-vulkan-drivers)" >&2; exit 3; }
[ -f /usr/include/vulkan/vulkan.h ] || { echo "shader-stats: vulkan.h not found (apt-get install libvulkan-dev)" >&2; exit 3; }

work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
cc -O1 -o "$work/pipeline_stats" "$root/tools/shader-stats/pipeline_stats.c" -lvulkan

# The source as the renderer builds it (src/gpu/shader.cpp): #includes expanded, the defines
# right after #version.
expand() {
  local line
  while IFS= read -r line || [ -n "$line" ]; do
    if [[ $line =~ ^[[:space:]]*#[[:space:]]*include[[:space:]]+\"([^\"]+)\" ]]; then
      expand "${BASH_REMATCH[1]}"
    else
      printf '%s\n' "$line"
    fi
  done < "$shaders/$1"
}
source_of() {  # FILE DEFINES...
  local file="$1"; shift
  expand "$file" | awk -v defs="$*" '
    /^#version/ && !done { print; n = split(defs, d, " "); for (i = 1; i <= n; ++i) { sub("=", " ", d[i]); print "#define " d[i] } done = 1; next }
    { print }'
}
spirv() {  # STAGE FILE OUT DEFINES...
  local stage="$1" file="$2" out="$3"; shift 3
  source_of "$file" "$@" > "$out.glsl"
  if ! glslangValidator -V -R --aml --sdub linea_uniforms 0 32 --sbb 16 -S "$stage" -o "$out" \
      "$out.glsl" > "$out.log" 2>&1; then
    echo "shader-stats: $file ($*) does not compile:" >&2
    cat "$out.log" >&2
    return 1
  fi
}

# name | vertex | fragment or compute | colour attachments | vertex attributes | defines
# The lighting pass's variants are those src/gpu/renderer.cpp builds (lightingVariant):
# lighting-shadowed is linea render's (statistics, no AOVs) for a scene of triangles and spheres,
# -quads for one with quads as well (pairs of a mesh's triangles: scene/occluders.h), -boxes for
# one with boxes (no quads), -nospheres for boxes and triangles (the variants below test every
# kind: the most registers), -tiles for a scene of every kind with the screen tiles'
# occluder lists (core/tile_lists.h; linea render's default at 72 sectors; the others walk each
# pixel's own cells), -aovs with --aov or linea view's diffuse, specular and heat views,
# -fraction the visible-fraction view, -picture linea view's picture (beauty only). Those are
# without receiver groups (scene/occluders.h); -groups is -quads with them (a room's meshes) and
# -tiles-groups -tiles with them (a tiled scene whose meshes have faces sharing a plane; the
# cafeteria, the desk and the library have none); -groups-first is
# -groups with the cells walked first (boxes or polygons long along a light's axis:
# light_buffer.h, kLongAlongTheAxis; the hotel room's walls make it the hotel room's program).
# A tiled program walks a light's own cells for point lights only, so the rooms' (none) walk no
# cells first (LINEA_FIRST_CELLS=0).
programs=(
  "gbuffer|gbuffer.vert|gbuffer.frag|5|3|"
  "lighting-shadowed|fullscreen.vert|lighting.frag|4|0|LINEA_SHADOWS=1 LINEA_AOV_OUTPUTS=0 LINEA_BOX_CELLS=0 LINEA_FIRST_CELLS=0 LINEA_QUADS=0 LINEA_LINEAR_WALK=1 LINEA_TEXEL_BUFFERS=1 LINEA_RECEIVER_GROUPS=0"
  "lighting-shadowed-quads|fullscreen.vert|lighting.frag|4|0|LINEA_SHADOWS=1 LINEA_AOV_OUTPUTS=0 LINEA_BOX_CELLS=0 LINEA_FIRST_CELLS=0 LINEA_LINEAR_WALK=1 LINEA_TEXEL_BUFFERS=1 LINEA_RECEIVER_GROUPS=0"
  "lighting-shadowed-groups|fullscreen.vert|lighting.frag|4|0|LINEA_SHADOWS=1 LINEA_AOV_OUTPUTS=0 LINEA_BOX_CELLS=0 LINEA_FIRST_CELLS=0 LINEA_LINEAR_WALK=1 LINEA_TEXEL_BUFFERS=1"
  "lighting-shadowed-groups-first|fullscreen.vert|lighting.frag|4|0|LINEA_SHADOWS=1 LINEA_AOV_OUTPUTS=0 LINEA_BOX_CELLS=0 LINEA_FIRST_CELLS=1 LINEA_LINEAR_WALK=1 LINEA_TEXEL_BUFFERS=1"
  "lighting-shadowed-boxes|fullscreen.vert|lighting.frag|4|0|LINEA_SHADOWS=1 LINEA_AOV_OUTPUTS=0 LINEA_QUADS=0 LINEA_LINEAR_WALK=1 LINEA_TEXEL_BUFFERS=1 LINEA_RECEIVER_GROUPS=0"
  "lighting-shadowed-tiles|fullscreen.vert|lighting.frag|4|0|LINEA_SHADOWS=1 LINEA_AOV_OUTPUTS=0 LINEA_LINEAR_WALK=2 LINEA_FIRST_CELLS=0 LINEA_TEXEL_BUFFERS=1 LINEA_RECEIVER_GROUPS=0"
  "lighting-shadowed-tiles-groups|fullscreen.vert|lighting.frag|4|0|LINEA_SHADOWS=1 LINEA_AOV_OUTPUTS=0 LINEA_LINEAR_WALK=2 LINEA_FIRST_CELLS=0 LINEA_TEXEL_BUFFERS=1"
  "lighting-shadowed-nospheres|fullscreen.vert|lighting.frag|4|0|LINEA_SHADOWS=1 LINEA_AOV_OUTPUTS=0 LINEA_SPHERES=0 LINEA_LINEAR_WALK=1 LINEA_TEXEL_BUFFERS=1 LINEA_RECEIVER_GROUPS=0"
  "lighting-shadowed-aovs|fullscreen.vert|lighting.frag|4|0|LINEA_SHADOWS=1 LINEA_AOV_OUTPUTS=1 LINEA_LINEAR_WALK=1 LINEA_TEXEL_BUFFERS=1 LINEA_RECEIVER_GROUPS=0"
  "lighting-shadowed-fraction|fullscreen.vert|lighting.frag|4|0|LINEA_SHADOWS=1 LINEA_AOV_OUTPUTS=1 LINEA_VISIBLE_FRACTION=1 LINEA_LINEAR_WALK=1 LINEA_TEXEL_BUFFERS=1 LINEA_RECEIVER_GROUPS=0"
  "lighting-shadowed-picture|fullscreen.vert|lighting.frag|4|0|LINEA_SHADOWS=1 LINEA_AOV_OUTPUTS=0 LINEA_STATS_OUTPUT=0 LINEA_LINEAR_WALK=1 LINEA_TEXEL_BUFFERS=1 LINEA_RECEIVER_GROUPS=0"
  "lighting-unshadowed|fullscreen.vert|lighting.frag|4|0|LINEA_SHADOWS=0 LINEA_AOV_OUTPUTS=0 LINEA_TEXEL_BUFFERS=1"
  "tonemap|fullscreen.vert|tonemap.frag|1|0|"
  "display|fullscreen.vert|display.frag|1|0|"
  "overlay|overlay.vert|overlay.frag|1|2|"
  "test-eval-linear-light||test/eval_linear_light.comp|0|0|"
)

printf '%-31s %-8s %-9s %6s %6s %8s %11s %13s\n' program family stage VGPRs SGPRs scratch waves/SIMD instructions
status=0
for entry in "${programs[@]}"; do
  IFS='|' read -r name vert frag colors attribs defines <<< "$entry"
  if [ ${#only[@]} -gt 0 ] && ! printf '%s\n' "${only[@]}" | grep -qx "$name"; then continue; fi
  read -r -a defs <<< "$defines" || true
  if [ -z "$vert" ]; then
    spirv comp "$frag" "$work/$name.comp.spv" "${defs[@]}" || { status=1; continue; }
    args=("$work/$name.comp.spv")
  else
    spirv vert "$vert" "$work/$name.vert.spv" "${defs[@]}" || { status=1; continue; }
    spirv frag "$frag" "$work/$name.frag.spv" "${defs[@]}" || { status=1; continue; }
    args=("$work/$name.vert.spv" "$work/$name.frag.spv" "$colors" "$attribs")
  fi
  for family in "${families[@]}"; do
    if ! RADV_FORCE_FAMILY="$family" VK_ICD_FILENAMES="$icd" \
        "$work/pipeline_stats" "${args[@]}" > "$work/stats.txt" 2> "$work/stats.err"; then
      echo "shader-stats: $name on $family:" >&2
      cat "$work/stats.err" >&2
      status=1
      continue
    fi
    if [ -n "$dump" ]; then
      mkdir -p "$dump"
      cp "$work/$name".*.glsl "$dump/" 2>/dev/null || true
      RADV_FORCE_FAMILY="$family" VK_ICD_FILENAMES="$icd" RADV_DEBUG=shaders,nocache \
        ACO_DEBUG=liveinfo "$work/pipeline_stats" "${args[@]}" > /dev/null \
        2> "$dump/$name.$family.aco.txt" || true
    fi
    awk -F'\t' -v name="$name" -v family="$family" '
      $1 == "Fragment Shader" || $1 == "Compute Shader" {
        stage = $1 == "Compute Shader" ? "compute" : "fragment"
        if ($2 == "VGPRs") v = $3; else if ($2 == "SGPRs") s = $3
        else if ($2 == "Scratch size") sc = $3; else if ($2 == "Subgroups per SIMD") w = $3
        else if ($2 == "Instructions") n = $3
      }
      END {
        if (n == "") { print "shader-stats: no statistics for " name > "/dev/stderr"; exit 1 }
        printf "%-31s %-8s %-9s %6d %6d %8d %11d %13d\n", name, family, stage, v, s, sc, w, n
      }' "$work/stats.txt" || status=1
  done
done
exit $status
