# libcsg's components. Each owns whole folders of src/ (see csg_add_component in cmake/);
# a component with no sources yet is skipped, so later ones may only depend on earlier ones.
set(CSG_COMPONENTS)

csg_add_component(core DIRS core io
  PUBLIC_LIBS Eigen3::Eigen nlohmann_json::nlohmann_json ZLIB::ZLIB Threads::Threads)
# Word vectors, sentence encoder, knowledge base, node / edge features.
csg_add_component(text DIRS text DEPS csg_core)
# The CSG-TL model: layers, forward / backward passes, weights file, training.
csg_add_component(model DIRS model DEPS csg_core)
# The model's hot kernels are compiled once per x86-64 instruction set and chosen at run time
# (src/model/dispatch.hpp), so the portable build runs them at the CPU's vector width.
if(TARGET csg_model AND CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang" AND CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|amd64)$")
  set_source_files_properties(model/kernels_avx2.cpp PROPERTIES COMPILE_OPTIONS "-mavx2;-mfma")
  set_source_files_properties(model/kernels_avx512.cpp PROPERTIES
    COMPILE_OPTIONS "-mavx512f;-mavx512vl;-mavx512dq;-mavx512bw;-mavx2;-mfma")
endif()
# Occupancy grid, A*, Dijkstra, likelihood map, regions and costs (Eq. 5-7).
csg_add_component(nav DIRS nav DEPS csg_core)
# OpenAI-compatible chat-completions client, prompts, reply cache.
find_package(CURL REQUIRED)
csg_add_component(llm DIRS llm DEPS csg_core PUBLIC_LIBS CURL::libcurl)
# Features, scorers and the localization pipeline: scene -> graph -> model -> Eq. 5-7.
csg_add_component(pipeline DIRS pipeline DEPS csg_text csg_model csg_nav csg_llm)
# Link-prediction evaluation: metrics, evaluate_links() behind csg-eval.
csg_add_component(eval DIRS eval DEPS csg_pipeline)
# Search simulator, the CSG-OS loop, policies, episodes and SR / SPL.
if(TARGET csg_pipeline)
  csg_add_component(search DIRS search DEPS csg_pipeline csg_nav)
endif()

set(CSG_COMPONENTS ${CSG_COMPONENTS} PARENT_SCOPE)
