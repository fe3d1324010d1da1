# Cooks the cache fuzzer's seeds with the current build (a committed cache file would go stale
# with every format change): small bundled assets, two levels per layer.
# usage: cmake -DMLOD=path/to/mlod -DASSETS=samples/assets -DOUT=dir -P cook_seeds.cmake
file(MAKE_DIRECTORY ${OUT})
foreach(asset simple-skin/SimpleSkin.gltf rigged-simple/RiggedSimple.glb rigged-figure/RiggedFigure.glb)
  get_filename_component(name ${asset} NAME_WE)
  execute_process(COMMAND ${MLOD} cook ${ASSETS}/${asset} -o ${OUT}/${name}.mlod --skeleton-levels 2 --mesh-levels 2
                    --motion-levels 2
                  RESULT_VARIABLE result OUTPUT_QUIET ERROR_QUIET)
  if(NOT result EQUAL 0)
    message(FATAL_ERROR "cook_seeds: mlod cook ${asset} failed (${result})")
  endif()
endforeach()
