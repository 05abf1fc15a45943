# media: stress laws, layers and free surface, the facet kernel, mesh import,
# and the disturbed-soil map (the only C++ file, the only user of OctoMap)
add_library(burrow_media_octomap OBJECT disturbed.cpp)
target_include_directories(burrow_media_octomap PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/include)
# OctoMap's headers carry OpenMP pragmas: no -fopenmp here, one map per thread
target_link_libraries(burrow_media_octomap PRIVATE burrow_core burrow_flags octomap)

add_library(burrow_media STATIC
  medium.c
  law_paper.c
  law_rft.c
  rft_table.c
  mesh.c
  mesh_import.c
  kernel.c
  $<TARGET_OBJECTS:burrow_media_octomap>)
target_include_directories(burrow_media PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
# the kernel's compare-and-select loops only vectorise when the compiler may
# assume no floating-point traps; values are unchanged (IEEE results, no
# reassociation), so results stay bit-reproducible
target_compile_options(burrow_media PRIVATE $<$<COMPILE_LANGUAGE:C>:-fno-trapping-math>)
target_link_libraries(burrow_media PUBLIC burrow_core m PRIVATE burrow_flags PkgConfig::ASSIMP PkgConfig::GSL octomap)
set_target_properties(burrow_media PROPERTIES LINKER_LANGUAGE CXX)
