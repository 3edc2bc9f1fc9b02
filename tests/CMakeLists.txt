# Tests mirror the source tree: tests/<module path>/ holds one file per header.
foreach(module core body json acquire symbol behavior motion figure voice)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/rhp/${module}/CMakeLists.txt)
    add_subdirectory(rhp/${module})
  endif()
endforeach()
# Tests of game/ and tools/ parts, mirroring their folders.
foreach(dir net game/sim game/render game/present game/ui game/app tools/packgen)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
add_subdirectory(fuzz)
add_subdirectory(e2e)
