# Applications on the public API: the headless `octaray` CLI (and, once its
# libraries are wired up, the ImGui editor). Both link octaray_editor_common.
add_subdirectory(common)
add_subdirectory(cli)
add_subdirectory(app)
