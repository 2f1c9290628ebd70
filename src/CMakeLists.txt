# libcsg's components. Each owns whole folders of src/ (see csg_add_component in cmake/);
# a component with no sources yet is skipped, so later ones may only depend on earlier ones.
set(CSG_COMPONENTS)

csg_add_component(core DIRS core io
  PUBLIC_LIBS Eigen3::Eigen nlohmann_json::nlohmann_json ZLIB::ZLIB Threads::Threads)
# simdjson, privately: the JSON lexer behind io::parse_json (src/io/json.cpp) and the knowledge
# base's reader (src/text/knowledge_fast.cpp); no public header includes it.
if(CSG_WITH_SIMDJSON)
  target_link_libraries(csg_core PRIVATE $<LINK_ONLY:simdjson::simdjson>)
  # Its definitions and include folder on the two files that include it, not on the targets: the
  # other components reuse csg_core's precompiled header, which a definition of its own would
  # make unusable to them (-Winvalid-pch).
  get_target_property(csg_simdjson_defs simdjson::simdjson INTERFACE_COMPILE_DEFINITIONS)
  get_target_property(csg_simdjson_dirs simdjson::simdjson INTERFACE_INCLUDE_DIRECTORIES)
  if(NOT csg_simdjson_defs)
    set(csg_simdjson_defs)
  endif()
  set_source_files_properties(io/json.cpp text/knowledge_fast.cpp PROPERTIES
    COMPILE_DEFINITIONS "CSG_WITH_SIMDJSON=1;${csg_simdjson_defs}" SKIP_PRECOMPILE_HEADERS ON)
  # Not the compiler's own folders (-isystem /usr/include breaks the C++ headers' #include_next).
  if(csg_simdjson_dirs)
    list(REMOVE_ITEM csg_simdjson_dirs ${CMAKE_CXX_IMPLICIT_INCLUDE_DIRECTORIES} /usr/include)
  endif()
  if(csg_simdjson_dirs)
    set_source_files_properties(io/json.cpp text/knowledge_fast.cpp PROPERTIES INCLUDE_DIRECTORIES "${csg_simdjson_dirs}")
  endif()
  set(CSG_CONFIG_EXTRA_DEPS "find_dependency(simdjson 3 CONFIG)" PARENT_SCOPE)
endif()
# Word vectors, sentence encoder, knowledge base and its bundle, request resolution (rule-based).
csg_add_component(text DIRS text DEPS csg_core)
if(CSG_WITH_SIMDJSON)
  target_link_libraries(csg_text PRIVATE $<LINK_ONLY:simdjson::simdjson>)
endif()
# The CSG-TL model: its input adapter (features, pair priors, co-occurrence counts), layers,
# forward / backward passes, weights file, trainer.
csg_add_component(model DIRS model DEPS csg_text)
# The model's hot kernels are compiled once per x86-64 instruction set and chosen at run time
# (src/model/dispatch.hpp), so the portable build runs them at the CPU's vector width.
if(TARGET csg_model AND CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang" AND CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|amd64)$")
  set_source_files_properties(model/kernels_avx2.cpp PROPERTIES COMPILE_OPTIONS "-mavx2;-mfma")
  set_source_files_properties(model/kernels_avx512.cpp PROPERTIES
    COMPILE_OPTIONS "-mavx512f;-mavx512vl;-mavx512dq;-mavx512bw;-mavx2;-mfma")
  # No precompiled header there: it would compile the standard library's and Eigen's inline
  # functions with AVX, and the linker may keep those copies for every caller.
  set_source_files_properties(model/kernels_avx2.cpp model/kernels_avx512.cpp PROPERTIES SKIP_PRECOMPILE_HEADERS ON)
endif()
# Adam's update (loss.cpp) runs over every parameter once per batch; without errno for sqrt its
# loop vectorises, with the same results. Its own flags rule out the shared precompiled header.
if(TARGET csg_model AND CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  set_source_files_properties(model/loss.cpp PROPERTIES COMPILE_OPTIONS "-fno-math-errno" SKIP_PRECOMPILE_HEADERS ON)
endif()
# Occupancy grid, A*, Dijkstra, likelihood map, regions and costs (Eq. 5-7).
csg_add_component(nav DIRS nav DEPS csg_core)
# OpenAI-compatible chat-completions client, prompts, reply cache, LLM request resolution. The
# only component that uses libcurl; nothing else includes its headers. It compiles against
# curl's headers and opens the library on the first request (dlopen: linked, libcurl and its
# TLS stack cost every tool's start-up ~6 ms), by the SONAME of the library found here.
if(CSG_WITH_LLM)
  find_package(CURL REQUIRED)
  csg_add_component(llm DIRS llm DEPS csg_text PUBLIC_LIBS ${CMAKE_DL_LIBS})
  target_include_directories(csg_llm PRIVATE $<TARGET_PROPERTY:CURL::libcurl,INTERFACE_INCLUDE_DIRECTORIES>)
  set(csg_curl_soname "libcurl.so.4")
  get_target_property(csg_curl_lib CURL::libcurl LOCATION)
  if(csg_curl_lib)
    get_filename_component(csg_curl_real "${csg_curl_lib}" REALPATH)
    get_filename_component(csg_curl_name "${csg_curl_real}" NAME)
    # libcurl-gnutls.so.4.8.0 -> libcurl-gnutls.so.4 (the ABI's major version)
    if(csg_curl_name MATCHES "^(.*\\.so\\.[0-9]+)")
      set(csg_curl_soname "${CMAKE_MATCH_1}")
    endif()
  endif()
  target_compile_definitions(csg_llm PRIVATE CSG_CURL_SONAME="${csg_curl_soname}")
  message(STATUS "libcsg: the LLM client opens ${csg_curl_soname} on first use")
endif()
# Scorers and the localization pipeline: scene -> graph -> model -> Eq. 5-7.
csg_add_component(pipeline DIRS pipeline DEPS csg_text csg_model csg_nav)
# Training-set assembly (iTHOR splits, prior counting) and training runs.
csg_add_component(train DIRS train DEPS csg_model)
# Link-prediction evaluation: metrics, the statistical baselines, evaluate_links() behind csg-eval.
csg_add_component(eval DIRS eval DEPS csg_pipeline)
# Pictures: the one SVG canvas, localization figures, learning curves.
csg_add_component(viz DIRS viz DEPS csg_pipeline)
# Search simulator, the CSG-OS loop, policies, episodes and SR / SPL.
if(TARGET csg_pipeline)
  csg_add_component(search DIRS search DEPS csg_pipeline csg_nav csg_viz)
endif()

set(CSG_COMPONENTS ${CSG_COMPONENTS} PARENT_SCOPE)
