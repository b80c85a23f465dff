// The display transform shared by the tonemap pass and linea view's debug views: the ACES
// filmic curve (Narkowicz 2015 fit) and sRGB encoding.
// x is bounded first: the curve is 1 from x = 7.25 on, and its x^2 would overflow to
// Inf / Inf = NaN beyond 1.8e19.
vec3 acesFilm(vec3 x) {
  x = min(x, vec3(1e4));
  return clamp((x * (2.51 * x + 0.03)) / (x * (2.43 * x + 0.59) + 0.14), 0.0, 1.0);
}

vec3 srgbEncode(vec3 c) {
  return mix(c * 12.92, 1.055 * pow(c, vec3(1.0 / 2.4)) - 0.055, step(vec3(0.0031308), c));
}
