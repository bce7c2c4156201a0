# glTF meshes through the CLI: `octaray build cube.gltf` and `octaray render
# cube.gltf` work directly, and a scene file can name the mesh (cmake -P).
#   -DOCTARAY=exe -DDATA=tests/cli/data -DWORK=dir
#
# cube.gltf is the cube [-1,1]^3. Fitted into the unit cube with the default
# 2% margin it spans [0.02, 0.98]; on a 64^3 grid that is [1.28, 62.72], so the
# voxels its faces touch are the shell of the 62^3 block 1..62: 62^3 - 60^3
# surface voxels, and all 62^3 when filled.
include(${CMAKE_CURRENT_LIST_DIR}/run.cmake)

math(EXPR surface "62 * 62 * 62 - 60 * 60 * 60")
math(EXPR filled "62 * 62 * 62")
foreach(variant "surface;" "filled;--solid")
  list(GET variant 0 kind)
  list(LENGTH variant n)
  set(flag "")
  if(n GREATER 1)
    list(GET variant 1 flag)
  endif()
  set(svo "${WORK}/cube_${kind}.svo")
  file(REMOVE "${svo}")
  run(${OCTARAY} build "${DATA}/cube.gltf" --depth 6 ${flag} -o "${svo}" --json)
  string(JSON triangles GET "${out}" scene mesh triangles)
  string(JSON closed GET "${out}" scene mesh closed)
  if(NOT triangles EQUAL 12 OR NOT closed)
    message(FATAL_ERROR "build ${kind}: expected 12 triangles of a closed mesh:\n${out}")
  endif()
  run(${OCTARAY} info "${svo}" --json)
  string(JSON solid GET "${out}" solid_voxels)
  if(NOT solid EQUAL ${kind})
    message(FATAL_ERROR "${kind} cube: ${solid} solid voxels, want ${${kind}}")
  endif()
  message("cube ${kind}: ${solid} solid voxels")
endforeach()

# The mesh rendered directly, the tree built from it, and a scene file that
# names it: the same image byte for byte (same camera, CPU backend).
set(view --camera-pos 1.55,1.15,1.85 --camera-target 0.5,0.5,0.5 --width 48 --height 36 --depth 6 --backend cpu)
run(${OCTARAY} render "${DATA}/cube.gltf" --solid ${view} -o "${WORK}/cube_mesh.png")
if(NOT out MATCHES "cube_mesh.png: 48x36 shaded, cube.gltf 64\\^3, cpu")
  message(FATAL_ERROR "render cube.gltf:\n${out}")
endif()
run(${OCTARAY} render "${WORK}/cube_filled.svo" ${view} -o "${WORK}/cube_svo.png")
run(${OCTARAY} render "${DATA}/cube_scene.json" --backend cpu -o "${WORK}/cube_scene.png")
foreach(other cube_svo cube_scene)
  execute_process(COMMAND ${CMAKE_COMMAND} -E compare_files "${WORK}/cube_mesh.png" "${WORK}/${other}.png" RESULT_VARIABLE differ)
  if(differ)
    message(FATAL_ERROR "cube_mesh.png and ${other}.png differ")
  endif()
endforeach()
# Looking at the cube's centre from outside, it fills the middle pixel: the
# render is not empty (the independent check is the solid count above).
run(${OCTARAY} render "${DATA}/cube.gltf" ${view} --mode depth -o "${WORK}/cube_depth.png" --stats-json "${WORK}/cube_depth.json")
file(READ "${WORK}/cube_depth.json" stats)
string(JSON pixels GET "${stats}" pixels)
string(JSON rays GET "${stats}" primary_rays)
if(NOT pixels EQUAL 1728 OR rays LESS 1 OR rays GREATER 1728)
  message(FATAL_ERROR "expected 48x36 = 1728 pixels, some of them cast: ${stats}")
endif()
message("mesh, tree and scene file renders agree")
