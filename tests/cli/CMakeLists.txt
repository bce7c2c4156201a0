# CLI smoke tests: run the `octaray` executable as a user would and check exit
# codes and output. Drivers are cmake -P scripts; cli_test_tool computes the
# expected answers without octaray code and makes damaged files.
if(NOT TARGET octaray)
  return()  # OCTARAY_BUILD_APPS=OFF
endif()

add_executable(cli_test_tool cli_test_tool.cpp)
target_link_libraries(cli_test_tool PRIVATE octaray_options)

set(work ${CMAKE_CURRENT_BINARY_DIR}/work)
file(MAKE_DIRECTORY ${work})
set(cli $<TARGET_FILE:octaray>)

# cli_expect(NAME RC "arg|arg|..." [EXPECT regex] [REJECT regex] [ABSENT path])
function(cli_expect name rc args)
  cmake_parse_arguments(PARSE_ARGV 3 opt "" "EXPECT;REJECT;ABSENT;FIXTURE" "")
  set(defs -DARGS=${args} -DEXPECT_RC=${rc})
  foreach(key EXPECT REJECT ABSENT)
    if(DEFINED opt_${key})
      list(APPEND defs "-D${key}=${opt_${key}}")
    endif()
  endforeach()
  add_test(NAME cli.${name} COMMAND ${CMAKE_COMMAND} ${defs} -P ${CMAKE_CURRENT_SOURCE_DIR}/expect.cmake)
  set_tests_properties(cli.${name} PROPERTIES LABELS cli TIMEOUT 120)
  if(DEFINED opt_FIXTURE)
    set_tests_properties(cli.${name} PROPERTIES FIXTURES_REQUIRED ${opt_FIXTURE})
  endif()
endfunction()

# Image files load OpenImageIO on first use only (runtime/src/import/image_codec.hpp);
# without its codec module, render says what is missing and writes nothing.
# (Sanitizer builds link the codec in: runtime/CMakeLists.txt says why.)
if(OCTARAY_CODEC_ON_DEMAND)
  add_executable(image_codec_on_demand image_codec_on_demand.cpp)
  target_link_libraries(image_codec_on_demand PRIVATE octaray::import octaray_options)
  add_test(NAME cli.image_codec_on_demand COMMAND image_codec_on_demand ${work}/codec_on_demand.png)
  set_tests_properties(cli.image_codec_on_demand PROPERTIES LABELS cli TIMEOUT 60)
  find_program(OCTARAY_ENV env)
endif()
if(OCTARAY_CODEC_ON_DEMAND AND OCTARAY_ENV)
  cli_expect(render_without_codec nonzero
             "${OCTARAY_ENV}|OCTARAY_IMAGE_CODEC=${work}/no_such_codec.so|${cli}|render|sphere|--depth|4|--backend|cpu|--width|16|--height|16|-o|${work}/no_codec.png"
             EXPECT "no_codec.png: image files need octaray's OpenImageIO codec .*could not be loaded" ABSENT ${work}/no_codec.png)
endif()

# Build the sphere and check `info` against an independent count, at every
# branching and with DAG sharing.
foreach(variant "8;OFF" "64;OFF" "512;OFF" "8;ON")
  list(GET variant 0 branching)
  list(GET variant 1 dag)
  set(name cli.sphere_roundtrip.b${branching})
  if(dag)
    string(APPEND name .dag)
  endif()
  add_test(NAME ${name} COMMAND ${CMAKE_COMMAND} -DOCTARAY=${cli} -DTOOL=$<TARGET_FILE:cli_test_tool> -DDEPTH=6
                                -DBRANCHING=${branching} -DDAG=${dag} -DOUT=${work}/sphere_b${branching}_${dag}.svo
                                -P ${CMAKE_CURRENT_SOURCE_DIR}/sphere_roundtrip.cmake)
  set_tests_properties(${name} PROPERTIES LABELS cli TIMEOUT 120)
endforeach()

# Rebranching a saved tree: the bytes a build writes at that branching.
add_test(NAME cli.sphere_rebranch COMMAND ${CMAKE_COMMAND} -DOCTARAY=${cli} -DTOOL=$<TARGET_FILE:cli_test_tool> -DDIR=${work}
                                          -P ${CMAKE_CURRENT_SOURCE_DIR}/sphere_rebranch.cmake)
set_tests_properties(cli.sphere_rebranch PROPERTIES LABELS cli TIMEOUT 120)

# Help and version.
cli_expect(help 0 "${cli}|--help" EXPECT "build.*info")
cli_expect(build_help 0 "${cli}|build|--help" EXPECT "sphere.*menger.*terrain.*mandelbulb.*csg")
cli_expect(version 0 "${cli}|--version" EXPECT "octaray ${PROJECT_VERSION}")

# Bad arguments: a clear message and a non-zero exit, never a crash.
cli_expect(no_command nonzero "${cli}" EXPECT "subcommand")
cli_expect(unknown_command nonzero "${cli}|frobnicate" EXPECT "frobnicate")
cli_expect(unknown_scene nonzero "${cli}|build|nosuch|-o|${work}/nosuch.svo"
           EXPECT "unknown scene 'nosuch'.*sphere, menger" ABSENT ${work}/nosuch.svo)
cli_expect(missing_output nonzero "${cli}|build|sphere" EXPECT "--output")
cli_expect(depth_zero nonzero "${cli}|build|sphere|--depth|0|-o|${work}/d0.svo" EXPECT "--depth" ABSENT ${work}/d0.svo)
cli_expect(depth_too_big nonzero "${cli}|build|sphere|--depth|21|-o|${work}/d21.svo" EXPECT "--depth")
cli_expect(depth_not_number nonzero "${cli}|build|sphere|--depth|ten|-o|${work}/dx.svo" EXPECT "--depth")
cli_expect(branching_seven nonzero "${cli}|build|sphere|--branching|7|-o|${work}/b7.svo"
           EXPECT "branching.*7" ABSENT ${work}/b7.svo)
cli_expect(threads_negative nonzero "${cli}|build|sphere|--threads|-1|-o|${work}/t.svo" EXPECT "--threads")
cli_expect(unknown_param nonzero "${cli}|build|sphere|--param|wobble=1|-o|${work}/p.svo" EXPECT "wobble")
cli_expect(param_not_name_value nonzero "${cli}|build|sphere|--param|wobble|-o|${work}/p.svo" EXPECT "name=value")
cli_expect(param_not_number nonzero "${cli}|build|sphere|--param|radius=big|-o|${work}/p.svo" EXPECT "radius.*not a number")
cli_expect(param_not_integer nonzero "${cli}|build|menger|--param|iterations=2.5|-o|${work}/p.svo" EXPECT "iterations.*not an integer")
cli_expect(param_not_colour nonzero "${cli}|build|sphere|--param|color=1,2|-o|${work}/p.svo" EXPECT "color.*not a colour")
cli_expect(param_out_of_range nonzero "${cli}|build|sphere|--param|radius=1e9|-o|${work}/p.svo" EXPECT "radius")
cli_expect(param_whole_number nonzero "${cli}|build|terrain|--param|seed=20000000|-o|${work}/p.svo"
           EXPECT "seed' = 20000000 is out of range \\[0, 16777215\\]")
cli_expect(param_beyond_float nonzero "${cli}|build|terrain|--param|seed=16777217|-o|${work}/p.svo"
           EXPECT "'16777217' is out of range")
cli_expect(params_applied 0 "${cli}|build|sphere|--depth|4|-p|radius=0.25|--param|color=0.1,0.2,0.3|-o|${work}/p.svo"
           EXPECT "radius=0.25 .*color=0.1,0.2,0.3")
cli_expect(output_dir_missing nonzero "${cli}|build|sphere|--depth|4|-o|${work}/no/such/dir/x.svo" EXPECT "does not exist")
cli_expect(info_no_file nonzero "${cli}|info" EXPECT "file")

# Unreadable and corrupt files: `info` names the file and the fault.
add_test(NAME cli.make_damaged_files COMMAND ${CMAKE_COMMAND} -DOCTARAY=${cli} -DTOOL=$<TARGET_FILE:cli_test_tool>
                                             -DDIR=${work} -P ${CMAKE_CURRENT_SOURCE_DIR}/make_damaged_files.cmake)
set_tests_properties(cli.make_damaged_files PROPERTIES LABELS cli FIXTURES_SETUP cli_damaged)
cli_expect(info_valid 0 "${cli}|info|${work}/valid.svo" EXPECT "valid" FIXTURE cli_damaged)
# Build options on a prebuilt tree are ignored with a warning, --param too.
cli_expect(render_svo_ignores_param 0
           "${cli}|render|${work}/valid.svo|-p|radius=0.1|--depth|5|--backend|cpu|--width|16|--height|16|-o|${work}/ignored.png"
           EXPECT "--depth and --param are ignored" FIXTURE cli_damaged)
# --branching on a prebuilt tree rebranches it; --param on one is ignored at build time too.
cli_expect(render_svo_rebranches 0
           "${cli}|render|${work}/valid.svo|--branching|512|--backend|cpu|--width|16|--height|16|-o|${work}/rebranched.png"
           REJECT "ignored" FIXTURE cli_damaged)
cli_expect(build_svo_ignores_depth 0 "${cli}|build|${work}/valid.svo|--depth|3|-p|radius=0.1|-o|${work}/rebranched_valid.svo"
           EXPECT "--depth, --solid and --param are ignored" FIXTURE cli_damaged)
cli_expect(build_svo_damaged nonzero "${cli}|build|${work}/flipped.svo|--branching|64|-o|${work}/from_flipped.svo"
           EXPECT "flipped.svo: checksum mismatch" ABSENT ${work}/from_flipped.svo FIXTURE cli_damaged)
cli_expect(build_svo_onto_itself nonzero "${cli}|build|${work}/valid.svo|--branching|64|-o|${work}/valid.svo"
           EXPECT "valid.svo" FIXTURE cli_damaged)
cli_expect(info_missing nonzero "${cli}|info|${work}/does_not_exist.svo" EXPECT "does_not_exist.svo: cannot open")
cli_expect(info_empty nonzero "${cli}|info|${work}/empty.svo" EXPECT "empty.svo: too short" FIXTURE cli_damaged)
cli_expect(info_truncated nonzero "${cli}|info|${work}/truncated.svo" EXPECT "truncated.svo: .*does not match" FIXTURE cli_damaged)
cli_expect(info_flipped nonzero "${cli}|info|${work}/flipped.svo" EXPECT "flipped.svo: checksum mismatch" FIXTURE cli_damaged)
cli_expect(info_bad_magic nonzero "${cli}|info|${work}/bad_magic.svo" EXPECT "bad_magic.svo: not an .svo file" FIXTURE cli_damaged)
cli_expect(info_bad_version nonzero "${cli}|info|${work}/bad_version.svo" EXPECT "bad_version.svo: format version 99" FIXTURE cli_damaged)

# Ctrl-C: SIGINT during a long build exits 130 with "cancelled" and writes nothing.
# The builder checks for cancellation at every node above the finest two
# levels; a depth-10 mandelbulb still takes far longer than the 4 s before
# the signal.
find_program(OCTARAY_TIMEOUT timeout)
if(OCTARAY_TIMEOUT)
  cli_expect(cancel_sigint 130
             "${OCTARAY_TIMEOUT}|--foreground|--preserve-status|-k|60|-s|INT|4|${cli}|build|mandelbulb|--depth|10|-o|${work}/cancel.svo"
             EXPECT "cancelled" ABSENT ${work}/cancel.svo)
endif()

# Outputs that are not writable regular files are refused before any work;
# signals and dead processes leave nothing behind; a DAG too large to expand;
# glTF URIs outside the model's folder, or naming a pipe or a folder.
foreach(case stats_json_fifo build_fifo render_fifo link_to_device dangling_link read_only stale_temporary sigterm
             dag_expansion gltf_uri_outside gltf_uri_fifo gltf_uri_folder scene_file_too_large)
  add_test(NAME cli.hostile.${case} COMMAND ${CMAKE_COMMAND} -DOCTARAY=${cli} -DTOOL=$<TARGET_FILE:cli_test_tool>
                                            -DDIR=${work}/hostile -DCASE=${case} -P ${CMAKE_CURRENT_SOURCE_DIR}/hostile_outputs.cmake)
  set_tests_properties(cli.hostile.${case} PROPERTIES LABELS cli TIMEOUT 120)
endforeach()

# Ctrl-C during the save (it was ignored: exit 0 and the file written).
find_program(OCTARAY_BASH bash)
if(OCTARAY_BASH)
  add_test(NAME cli.cancel_during_save COMMAND ${OCTARAY_BASH} ${CMAKE_CURRENT_SOURCE_DIR}/cancel_during_save.sh ${cli}
                                               ${work}/cancel_save)
  set_tests_properties(cli.cancel_during_save PROPERTIES LABELS cli TIMEOUT 300 RUN_SERIAL TRUE)
endif()

# render: every kind of scene source, AOV and stats files, and clear errors.
set(data ${CMAKE_CURRENT_SOURCE_DIR}/data)
cli_expect(render_builtin 0 "${cli}|render|sphere|--depth|5|--width|40|--height|30|-o|${work}/sphere.png|--aov|${work}/sphere_aov.exr|--stats-json|${work}/sphere_stats.json"
           EXPECT "sphere.png: 40x30 shaded, sphere 32\\^3, (gpu|cpu), [0-9]+ rays")
cli_expect(render_cpu_backend 0 "${cli}|render|sphere|--depth|5|--width|40|--height|30|--backend|cpu|-o|${work}/sphere_cpu.png"
           EXPECT "sphere_cpu.png: 40x30 shaded, sphere 32\\^3, cpu, [0-9]+ rays")
cli_expect(render_bad_backend nonzero "${cli}|render|sphere|--backend|vulkan|-o|${work}/vk.png" EXPECT "--backend")
cli_expect(render_scene_file 0 "${cli}|render|${data}/small_sphere.json|-o|${work}/small.exr"
           EXPECT "small.exr: 64x48 normals, sphere 32\\^3")
cli_expect(render_svo 0 "${cli}|render|${work}/valid.svo|--width|32|--height|24|--mode|depth|-o|${work}/valid.png"
           EXPECT "valid.png: 32x24 depth" FIXTURE cli_damaged)
cli_expect(render_corrupt_svo nonzero "${cli}|render|${work}/flipped.svo|-o|${work}/flipped.png"
           EXPECT "flipped.svo: checksum mismatch" ABSENT ${work}/flipped.png FIXTURE cli_damaged)
cli_expect(render_typo_key 1 "${cli}|render|${data}/typo_key.json|-o|${work}/typo.png"
           EXPECT "typo_key.json: render.lod_bais: unknown key" ABSENT ${work}/typo.png)
cli_expect(render_empty_svo_path 1 "${cli}|render|${data}/empty_svo_path.json|-o|${work}/empty_svo.png"
           EXPECT "generator.svo: must be a path" ABSENT ${work}/empty_svo.png)
cli_expect(render_far_camera 2 "${cli}|render|sphere|--depth|4|--camera-pos|1e38,1e38,1e38|-o|${work}/far.png"
           EXPECT "--camera-pos: each coordinate must lie within" ABSENT ${work}/far.png)
cli_expect(render_out_of_range nonzero "${cli}|render|${data}/out_of_range.json|-o|${work}/range.png"
           EXPECT "render.lod_bias: must be in 0..64")
cli_expect(render_bad_param nonzero "${cli}|render|${data}/bad_param.json|-o|${work}/param.png"
           EXPECT "generator.params.radius: must be a number")
# Scene files are refused without their marker or with a key given twice;
# names quoted from them are escaped, never cut at a NUL or sent to the terminal.
cli_expect(render_no_marker 1 "${cli}|render|${data}/no_marker.json|-o|${work}/nm.png"
           EXPECT "no_marker.json: not an octaray scene file \\(no \"octaray_scene\": 1 marker\\)" ABSENT ${work}/nm.png)
cli_expect(render_duplicate_key 1 "${cli}|render|${data}/duplicate_key.json|-o|${work}/dk.png"
           EXPECT "duplicate_key.json: render.exposure: duplicate key" ABSENT ${work}/dk.png)
cli_expect(render_nul_in_name 1 "${cli}|render|${data}/nul_name.json|-o|${work}/nul.png"
           EXPECT "unknown scene 'sph\\\\x00ere\\\\x1b.2J'" ABSENT ${work}/nul.png)
cli_expect(render_broken_json nonzero "${cli}|render|${data}/broken.json|-o|${work}/broken.png" EXPECT "not valid JSON")
cli_expect(render_missing_scene_file 1 "${cli}|render|${work}/none.json|-o|${work}/none.png" EXPECT "none.json: cannot open")
cli_expect(render_bad_mode nonzero "${cli}|render|sphere|--depth|4|--mode|wireframe|-o|${work}/m.png" EXPECT "unknown render mode 'wireframe'")
cli_expect(render_bad_camera nonzero "${cli}|render|sphere|--depth|4|--camera-pos|1,2|-o|${work}/c.png" EXPECT "--camera-pos: expected x,y,z")
cli_expect(render_nan_camera nonzero "${cli}|render|sphere|--depth|4|--camera-pos|nan,0,0|-o|${work}/c.png" EXPECT "--camera-pos")
# A frame past the stated limits is refused before the tree is built.
cli_expect(render_frame_too_large 2 "${cli}|render|sphere|--depth|9|--width|16384|--height|16384|-o|${work}/huge.png"
           EXPECT "image size 16384x16384 has 268435456 pixels, over the limit of 67108864" REJECT "building" ABSENT ${work}/huge.png)
cli_expect(render_bad_extension nonzero "${cli}|render|sphere|--depth|4|--width|8|--height|8|-o|${work}/x.notanimage" EXPECT "x.notanimage")

# glTF meshes: build, info and render straight from a .gltf, and scene files
# that name a mesh; bad mesh input is a clear error.
add_test(NAME cli.mesh_roundtrip COMMAND ${CMAKE_COMMAND} -DOCTARAY=${cli} -DDATA=${data} -DWORK=${work}
                                         -P ${CMAKE_CURRENT_SOURCE_DIR}/mesh_roundtrip.cmake)
set_tests_properties(cli.mesh_roundtrip PROPERTIES LABELS cli TIMEOUT 120)
cli_expect(mesh_missing nonzero "${cli}|build|${work}/no_such_model.glb|-o|${work}/nm.svo"
           EXPECT "no_such_model.glb" ABSENT ${work}/nm.svo)
cli_expect(mesh_broken nonzero "${cli}|render|${data}/broken.json.glb|-o|${work}/mb.png" EXPECT "broken.json.glb" ABSENT ${work}/mb.png)
cli_expect(mesh_with_param nonzero "${cli}|build|${data}/cube.gltf|-p|radius=1|-o|${work}/mp.svo"
           EXPECT "meshes have no parameters" ABSENT ${work}/mp.svo)
cli_expect(mesh_scene_with_params nonzero "${cli}|render|${data}/mesh_with_params.json|-o|${work}/mp.png"
           EXPECT "generator.params: applies to \"name\" only")
cli_expect(solid_on_builtin nonzero "${cli}|build|sphere|--solid|-o|${work}/ss.svo" EXPECT "--solid applies to meshes")
# A real scanned mesh where ../shared/models is checked out beside the
# repository (it is optional); the generated cube.gltf cases above always run.
set(bunny ${PROJECT_SOURCE_DIR}/../shared/models/stanford-bunny/bun_zipper.glb)
if(EXISTS ${bunny})
  cli_expect(mesh_bunny 0 "${cli}|render|${bunny}|--depth|7|--width|64|--height|48|--backend|cpu|-o|${work}/bunny.png"
             EXPECT "bunny.png: 64x48 shaded, bun_zipper.glb 128\\^3, cpu")
else()
  message(STATUS "cli.mesh_bunny skipped: ${bunny} not found (the generated cube.gltf tests still run)")
endif()

# Camera paths and the beam/reprojection switches.
add_test(NAME cli.path_render COMMAND ${CMAKE_COMMAND} -DOCTARAY=${cli} -DDATA=${data} -DWORK=${work}
                                      -P ${CMAKE_CURRENT_SOURCE_DIR}/path_render.cmake)
set_tests_properties(cli.path_render PROPERTIES LABELS cli TIMEOUT 120)
cli_expect(path_missing nonzero "${cli}|render|sphere|--depth|4|--path|${work}/no_path.json|-o|${work}/p%d.png" EXPECT "no_path.json: cannot open")
cli_expect(path_bad_key nonzero "${cli}|render|sphere|--depth|4|--path|${data}/bad_path.json|-o|${work}/p%d.png"
           EXPECT "bad_path.json: keys\\[0\\].fvo: unknown key")
cli_expect(path_bad_pattern nonzero "${cli}|render|sphere|--depth|4|--path|${data}/orbit_path.json|-o|${work}/plain.png"
           EXPECT "one frame number" ABSENT ${work}/plain.png)
cli_expect(path_numbered_folders 0 "${cli}|render|sphere|--depth|4|--width|16|--height|16|--backend|cpu|--path|${data}/orbit_path.json|--frames|2|-o|${work}/run%d/f.png"
           EXPECT "run2/f.png: frame 2/2")
cli_expect(path_frame_is_stats nonzero "${cli}|render|sphere|--depth|4|--width|16|--height|16|--backend|cpu|--path|${data}/orbit_path.json|--frames|3|-o|${work}/clash%d.png|--stats-json|${work}/clash2.png"
           EXPECT "frame 2 would replace .*clash2.png" ABSENT ${work}/clash1.png)
cli_expect(path_frame_format nonzero "${cli}|render|sphere|--depth|4|--path|${data}/orbit_path.json|--frames|2|-o|${work}/fmt/%d.txt"
           EXPECT "frame names must end in .png" ABSENT ${work}/fmt)
cli_expect(path_wide_number 0 "${cli}|render|sphere|--depth|4|--width|16|--height|16|--backend|cpu|--path|${data}/orbit_path.json|--frames|2|-o|${work}/wide/%040d.png"
           EXPECT "0000000000000000000000000000000000000002.png: frame 2/2")

# Outputs are checked before any work: none may replace an input or another output.
cli_expect(render_stats_over_input 2 "${cli}|render|${work}/valid.svo|--backend|cpu|-o|${work}/vi.png|--stats-json|${work}/valid.svo"
           EXPECT "--stats-json .*valid.svo: is the input" ABSENT ${work}/vi.png FIXTURE cli_damaged)
cli_expect(render_aov_over_image 2 "${cli}|render|sphere|--depth|4|-o|${work}/same.exr|--aov|${work}/same.exr"
           EXPECT "--aov .*same.exr: is also the -o file" ABSENT ${work}/same.exr)
cli_expect(render_aov_not_exr 2 "${cli}|render|sphere|--depth|4|-o|${work}/ap.png|--aov|${work}/ap_aov.png"
           EXPECT "ap_aov.png: the file name must end in .exr" ABSENT ${work}/ap.png)
cli_expect(render_output_folder_missing 2 "${cli}|render|sphere|--depth|4|-o|${work}/no/such/x.png" EXPECT "does not exist")
# An absurd depth stops at the memory limit with an error, and writes nothing.
cli_expect(build_memory_limit 1 "${cli}|build|sphere|--depth|20|--max-memory|16|-o|${work}/deep.svo"
           EXPECT "memory passed its limit of 16.0 MiB.*--max-memory" ABSENT ${work}/deep.svo)
cli_expect(build_over_mesh 2 "${cli}|build|${data}/cube.gltf|-o|${data}/cube.gltf" EXPECT "must end in .svo")
cli_expect(render_fov_nan 2 "${cli}|render|sphere|--depth|4|--fov|nan|-o|${work}/fn.png" EXPECT "--fov: must be a number" ABSENT ${work}/fn.png)
cli_expect(render_camera_on_target 2 "${cli}|render|sphere|--depth|4|--camera-pos|1,1,1|--camera-target|1,1,1|-o|${work}/ct.png"
           EXPECT "must differ from the camera position" ABSENT ${work}/ct.png)
cli_expect(frames_without_path nonzero "${cli}|render|sphere|--depth|4|--frames|3|-o|${work}/f.png" EXPECT "--frames needs --path")
cli_expect(beam_bad_value nonzero "${cli}|render|sphere|--depth|4|--beam|maybe|-o|${work}/b.png" EXPECT "--beam")

cli_expect(bench_json_folder_missing 2 "${cli}|bench|sphere|--quick|--json|${work}/no/such/b.json" EXPECT "--json .*does not exist")
cli_expect(bench_streaming_json_folder_missing 2 "${cli}|bench|--streaming|--json|${work}/no/such/s.json" EXPECT "--json .*does not exist")
cli_expect(bench_streaming_protocol_option 2 "${cli}|bench|--streaming|--depth|5" EXPECT "--depth is an option of the protocol")
cli_expect(bench_unknown_scene_first 1 "${cli}|bench|sphere|teapot|--quick|--json|${work}/bt.json" EXPECT "unknown scene 'teapot'"
           REJECT "== sphere" ABSENT ${work}/bt.json)

# The benchmark protocol, end to end, tiny.
add_test(NAME cli.bench_quick COMMAND ${CMAKE_COMMAND} -DOCTARAY=${cli} -DWORK=${work}
                                      -P ${CMAKE_CURRENT_SOURCE_DIR}/bench_quick.cmake)
set_tests_properties(cli.bench_quick PROPERTIES LABELS cli TIMEOUT 300)
