// Prints the compiler's statistics of one pipeline, built offline by a Vulkan driver with
// VK_KHR_pipeline_executable_properties (tools/shader-stats.sh runs it under Mesa's RADV with
// RADV_FORCE_FAMILY, which needs no GPU). Usage:
//   pipeline_stats VERT.spv FRAG.spv COLOR_ATTACHMENTS VERTEX_ATTRIBUTES
//   pipeline_stats COMP.spv
// The descriptor layout is the one shader-stats.sh compiles for: set 0, bindings 0-15 combined
// image samplers (the shaders' own units), 16-31 storage buffers (--sbb 16), 32 the uniform
// block of the loose uniforms (--sdub). Output: one line per executable and statistic,
//   STAGE<TAB>NAME<TAB>VALUE
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <vulkan/vulkan.h>

static void check(VkResult r, const char* what) {
  if (r != VK_SUCCESS) {
    fprintf(stderr, "pipeline_stats: %s failed (VkResult %d)\n", what, (int)r);
    exit(1);
  }
}

static VkShaderModule loadModule(VkDevice dev, const char* path) {
  FILE* f = fopen(path, "rb");
  if (!f) {
    fprintf(stderr, "pipeline_stats: cannot read %s\n", path);
    exit(1);
  }
  fseek(f, 0, SEEK_END);
  long n = ftell(f);
  fseek(f, 0, SEEK_SET);
  uint32_t* code = malloc((size_t)n);
  if (fread(code, 1, (size_t)n, f) != (size_t)n) {
    fprintf(stderr, "pipeline_stats: short read of %s\n", path);
    exit(1);
  }
  fclose(f);
  VkShaderModuleCreateInfo ci = {VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO};
  ci.codeSize = (size_t)n;
  ci.pCode = code;
  VkShaderModule m;
  check(vkCreateShaderModule(dev, &ci, NULL, &m), "vkCreateShaderModule");
  free(code);
  return m;
}

int main(int argc, char** argv) {
  const int compute = argc == 2;
  if (!compute && argc != 5) {
    fprintf(stderr, "usage: pipeline_stats VERT.spv FRAG.spv COLORS ATTRIBS | COMP.spv\n");
    return 2;
  }
  VkApplicationInfo app = {VK_STRUCTURE_TYPE_APPLICATION_INFO};
  app.apiVersion = VK_API_VERSION_1_3;
  VkInstanceCreateInfo ici = {VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO};
  ici.pApplicationInfo = &app;
  VkInstance inst;
  check(vkCreateInstance(&ici, NULL, &inst), "vkCreateInstance");
  uint32_t count = 1;
  VkPhysicalDevice phys;
  VkResult r = vkEnumeratePhysicalDevices(inst, &count, &phys);
  if ((r != VK_SUCCESS && r != VK_INCOMPLETE) || count == 0) {
    fprintf(stderr, "pipeline_stats: no Vulkan device (RADV_FORCE_FAMILY set?)\n");
    return 1;
  }
  VkPhysicalDeviceProperties props;
  vkGetPhysicalDeviceProperties(phys, &props);
  printf("device\t%s\n", props.deviceName);

  float prio = 1.0f;
  VkDeviceQueueCreateInfo qci = {VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO};
  qci.queueCount = 1;
  qci.pQueuePriorities = &prio;
  VkPhysicalDevicePipelineExecutablePropertiesFeaturesKHR exe = {
      VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PIPELINE_EXECUTABLE_PROPERTIES_FEATURES_KHR};
  exe.pipelineExecutableInfo = VK_TRUE;
  VkPhysicalDeviceVulkan13Features v13 = {VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_3_FEATURES};
  v13.dynamicRendering = VK_TRUE;
  v13.pNext = &exe;
  const char* exts[] = {VK_KHR_PIPELINE_EXECUTABLE_PROPERTIES_EXTENSION_NAME};
  VkDeviceCreateInfo dci = {VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO};
  dci.pNext = &v13;
  dci.queueCreateInfoCount = 1;
  dci.pQueueCreateInfos = &qci;
  dci.enabledExtensionCount = 1;
  dci.ppEnabledExtensionNames = exts;
  VkDevice dev;
  check(vkCreateDevice(phys, &dci, NULL, &dev), "vkCreateDevice");

  VkDescriptorSetLayoutBinding bindings[33];
  for (uint32_t b = 0; b < 33; ++b) {
    bindings[b] = (VkDescriptorSetLayoutBinding){0};
    bindings[b].binding = b;
    bindings[b].descriptorCount = 1;
    bindings[b].stageFlags = VK_SHADER_STAGE_ALL;
    bindings[b].descriptorType = b < 16   ? VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER
                                 : b < 32 ? VK_DESCRIPTOR_TYPE_STORAGE_BUFFER
                                          : VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER;
  }
  VkDescriptorSetLayoutCreateInfo dsl = {VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO};
  dsl.bindingCount = 33;
  dsl.pBindings = bindings;
  VkDescriptorSetLayout setLayout;
  check(vkCreateDescriptorSetLayout(dev, &dsl, NULL, &setLayout), "vkCreateDescriptorSetLayout");
  VkPipelineLayoutCreateInfo pli = {VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO};
  pli.setLayoutCount = 1;
  pli.pSetLayouts = &setLayout;
  VkPipelineLayout layout;
  check(vkCreatePipelineLayout(dev, &pli, NULL, &layout), "vkCreatePipelineLayout");

  VkPipeline pipe;
  if (compute) {
    VkComputePipelineCreateInfo cci = {VK_STRUCTURE_TYPE_COMPUTE_PIPELINE_CREATE_INFO};
    cci.flags = VK_PIPELINE_CREATE_CAPTURE_STATISTICS_BIT_KHR;
    cci.stage =
        (VkPipelineShaderStageCreateInfo){VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO};
    cci.stage.stage = VK_SHADER_STAGE_COMPUTE_BIT;
    cci.stage.module = loadModule(dev, argv[1]);
    cci.stage.pName = "main";
    cci.layout = layout;
    check(vkCreateComputePipelines(dev, VK_NULL_HANDLE, 1, &cci, NULL, &pipe),
          "vkCreateComputePipelines");
  } else {
    const uint32_t colors = (uint32_t)atoi(argv[3]);
    const uint32_t attribs = (uint32_t)atoi(argv[4]);
    if (colors > 8 || attribs > 16) {
      fprintf(stderr, "pipeline_stats: at most 8 colour attachments and 16 attributes\n");
      return 2;
    }
    VkPipelineShaderStageCreateInfo stages[2];
    for (int i = 0; i < 2; ++i) {
      stages[i] =
          (VkPipelineShaderStageCreateInfo){VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO};
      stages[i].stage = i == 0 ? VK_SHADER_STAGE_VERTEX_BIT : VK_SHADER_STAGE_FRAGMENT_BIT;
      stages[i].module = loadModule(dev, argv[1 + i]);
      stages[i].pName = "main";
    }
    // One vec4 per attribute location, all from one interleaved binding.
    VkVertexInputBindingDescription vb = {0, 16 * (attribs ? attribs : 1),
                                          VK_VERTEX_INPUT_RATE_VERTEX};
    VkVertexInputAttributeDescription va[16];
    for (uint32_t a = 0; a < attribs; ++a)
      va[a] = (VkVertexInputAttributeDescription){a, 0, VK_FORMAT_R32G32B32A32_SFLOAT, 16 * a};
    VkPipelineVertexInputStateCreateInfo vi = {
        VK_STRUCTURE_TYPE_PIPELINE_VERTEX_INPUT_STATE_CREATE_INFO};
    vi.vertexBindingDescriptionCount = attribs ? 1 : 0;
    vi.pVertexBindingDescriptions = &vb;
    vi.vertexAttributeDescriptionCount = attribs;
    vi.pVertexAttributeDescriptions = va;
    VkPipelineInputAssemblyStateCreateInfo ia = {
        VK_STRUCTURE_TYPE_PIPELINE_INPUT_ASSEMBLY_STATE_CREATE_INFO};
    ia.topology = VK_PRIMITIVE_TOPOLOGY_TRIANGLE_LIST;
    VkViewport vp = {0, 0, 1920, 1080, 0, 1};
    VkRect2D sc = {{0, 0}, {1920, 1080}};
    VkPipelineViewportStateCreateInfo vps = {VK_STRUCTURE_TYPE_PIPELINE_VIEWPORT_STATE_CREATE_INFO};
    vps.viewportCount = 1;
    vps.pViewports = &vp;
    vps.scissorCount = 1;
    vps.pScissors = &sc;
    VkPipelineRasterizationStateCreateInfo rs = {
        VK_STRUCTURE_TYPE_PIPELINE_RASTERIZATION_STATE_CREATE_INFO};
    rs.lineWidth = 1.0f;
    VkPipelineMultisampleStateCreateInfo ms = {
        VK_STRUCTURE_TYPE_PIPELINE_MULTISAMPLE_STATE_CREATE_INFO};
    ms.rasterizationSamples = VK_SAMPLE_COUNT_1_BIT;
    VkPipelineDepthStencilStateCreateInfo ds = {
        VK_STRUCTURE_TYPE_PIPELINE_DEPTH_STENCIL_STATE_CREATE_INFO};
    ds.depthTestEnable = VK_TRUE;
    ds.depthWriteEnable = VK_TRUE;
    ds.depthCompareOp = VK_COMPARE_OP_LESS;
    VkPipelineColorBlendAttachmentState cba[8];
    VkFormat formats[8];
    for (uint32_t c = 0; c < 8; ++c) {
      cba[c] = (VkPipelineColorBlendAttachmentState){0};
      cba[c].colorWriteMask = 0xf;
      formats[c] = VK_FORMAT_R32G32B32A32_SFLOAT;
    }
    VkPipelineColorBlendStateCreateInfo cb = {
        VK_STRUCTURE_TYPE_PIPELINE_COLOR_BLEND_STATE_CREATE_INFO};
    cb.attachmentCount = colors;
    cb.pAttachments = cba;
    VkPipelineRenderingCreateInfo ri = {VK_STRUCTURE_TYPE_PIPELINE_RENDERING_CREATE_INFO};
    ri.colorAttachmentCount = colors;
    ri.pColorAttachmentFormats = formats;
    ri.depthAttachmentFormat = VK_FORMAT_D32_SFLOAT;
    VkGraphicsPipelineCreateInfo gci = {VK_STRUCTURE_TYPE_GRAPHICS_PIPELINE_CREATE_INFO};
    gci.pNext = &ri;
    gci.flags = VK_PIPELINE_CREATE_CAPTURE_STATISTICS_BIT_KHR;
    gci.stageCount = 2;
    gci.pStages = stages;
    gci.pVertexInputState = &vi;
    gci.pInputAssemblyState = &ia;
    gci.pViewportState = &vps;
    gci.pRasterizationState = &rs;
    gci.pMultisampleState = &ms;
    gci.pDepthStencilState = &ds;
    gci.pColorBlendState = &cb;
    gci.layout = layout;
    check(vkCreateGraphicsPipelines(dev, VK_NULL_HANDLE, 1, &gci, NULL, &pipe),
          "vkCreateGraphicsPipelines");
  }

  PFN_vkGetPipelineExecutablePropertiesKHR getProps =
      (PFN_vkGetPipelineExecutablePropertiesKHR)vkGetDeviceProcAddr(
          dev, "vkGetPipelineExecutablePropertiesKHR");
  PFN_vkGetPipelineExecutableStatisticsKHR getStats =
      (PFN_vkGetPipelineExecutableStatisticsKHR)vkGetDeviceProcAddr(
          dev, "vkGetPipelineExecutableStatisticsKHR");
  if (!getProps || !getStats) {
    fprintf(stderr, "pipeline_stats: VK_KHR_pipeline_executable_properties missing\n");
    return 1;
  }
  VkPipelineInfoKHR pinfo = {VK_STRUCTURE_TYPE_PIPELINE_INFO_KHR};
  pinfo.pipeline = pipe;
  uint32_t nexe = 0;
  check(getProps(dev, &pinfo, &nexe, NULL), "vkGetPipelineExecutablePropertiesKHR");
  VkPipelineExecutablePropertiesKHR* ep = calloc(nexe, sizeof *ep);
  for (uint32_t i = 0; i < nexe; ++i)
    ep[i].sType = VK_STRUCTURE_TYPE_PIPELINE_EXECUTABLE_PROPERTIES_KHR;
  check(getProps(dev, &pinfo, &nexe, ep), "vkGetPipelineExecutablePropertiesKHR");
  for (uint32_t i = 0; i < nexe; ++i) {
    VkPipelineExecutableInfoKHR einfo = {VK_STRUCTURE_TYPE_PIPELINE_EXECUTABLE_INFO_KHR};
    einfo.pipeline = pipe;
    einfo.executableIndex = i;
    uint32_t nst = 0;
    check(getStats(dev, &einfo, &nst, NULL), "vkGetPipelineExecutableStatisticsKHR");
    VkPipelineExecutableStatisticKHR* st = calloc(nst, sizeof *st);
    for (uint32_t k = 0; k < nst; ++k)
      st[k].sType = VK_STRUCTURE_TYPE_PIPELINE_EXECUTABLE_STATISTIC_KHR;
    check(getStats(dev, &einfo, &nst, st), "vkGetPipelineExecutableStatisticsKHR");
    for (uint32_t k = 0; k < nst; ++k) {
      printf("%s\t%s\t", ep[i].name, st[k].name);
      switch (st[k].format) {
        case VK_PIPELINE_EXECUTABLE_STATISTIC_FORMAT_BOOL32_KHR:
          printf("%u\n", st[k].value.b32);
          break;
        case VK_PIPELINE_EXECUTABLE_STATISTIC_FORMAT_INT64_KHR:
          printf("%lld\n", (long long)st[k].value.i64);
          break;
        case VK_PIPELINE_EXECUTABLE_STATISTIC_FORMAT_UINT64_KHR:
          printf("%llu\n", (unsigned long long)st[k].value.u64);
          break;
        default:
          printf("%g\n", st[k].value.f64);
      }
    }
    free(st);
  }
  free(ep);
  vkDestroyPipeline(dev, pipe, NULL);
  vkDestroyPipelineLayout(dev, layout, NULL);
  vkDestroyDescriptorSetLayout(dev, setLayout, NULL);
  vkDestroyDevice(dev, NULL);
  vkDestroyInstance(inst, NULL);
  return 0;
}
