# safedoor_video: SceneRecorder, the component that records the scene's configuration during a run.
add_library(safedoor_video STATIC scene_recorder.cpp)
target_include_directories(safedoor_video PUBLIC ${PROJECT_SOURCE_DIR}/components)
target_link_libraries(safedoor_video PUBLIC safedoor_runtime safedoor_lwr_sim)

# safedoor_video_render: SceneRenderer, MuJoCo's renderer in an OSMesa context (Debian: libosmesa6-dev),
# used after a run by the Python module safedoor._render; nothing on the control path links it.
if(NOT SAFEDOOR_PYTHON)
  return()
endif()
find_package(PkgConfig REQUIRED)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
add_library(safedoor_video_render STATIC scene_renderer.cpp)
target_include_directories(safedoor_video_render PUBLIC ${PROJECT_SOURCE_DIR}/components)
target_link_libraries(safedoor_video_render PUBLIC safedoor_door_scene mujoco::mujoco PRIVATE PkgConfig::OSMESA)
