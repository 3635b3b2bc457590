# The Python extension safedoor._core, built for the interpreter that runs the tests (the venv's),
# and placed inside the package folder so that an editable install finds it.
set(PYBIND11_FINDPYTHON ON)
find_package(Python 3.9 REQUIRED COMPONENTS Interpreter Development.Module)
# pybind11 from the venv when it has one: Debian's 2.10 predates numpy 2, whose arrays it misreads.
execute_process(COMMAND ${Python_EXECUTABLE} -m pybind11 --cmakedir
                OUTPUT_VARIABLE SAFEDOOR_PYBIND11_DIR OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
find_package(pybind11 2.12 CONFIG REQUIRED HINTS ${SAFEDOOR_PYBIND11_DIR})

pybind11_add_module(_core NO_EXTRAS src/module.cpp src/errors.cpp src/values.cpp src/deployment.cpp src/component.cpp
                    src/port.cpp src/kinematics.cpp src/door_dynamics.cpp src/constants.cpp
                    src/body_regions.cpp)
target_link_libraries(_core PRIVATE safedoor_all_components safedoor_kinematics safedoor_door_scene)
set_target_properties(_core PROPERTIES
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/safedoor
  LIBRARY_OUTPUT_DIRECTORY_RELEASE ${CMAKE_CURRENT_SOURCE_DIR}/safedoor
  LIBRARY_OUTPUT_DIRECTORY_DEBUG ${CMAKE_CURRENT_SOURCE_DIR}/safedoor)

add_test(NAME pytest
  COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${PROJECT_SOURCE_DIR}/test/python
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(pytest PROPERTIES TIMEOUT 1800 ENVIRONMENT "SAFEDOOR_SOURCE_DIR=${PROJECT_SOURCE_DIR}")

# safedoor._render: the offscreen renderer of videos and stills (components/video), its own module so
# that safedoor._core, and with it the control stack, never loads OSMesa.
pybind11_add_module(_render NO_EXTRAS src/render_module.cpp)
target_link_libraries(_render PRIVATE safedoor_video_render)
set_target_properties(_render PROPERTIES
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/safedoor
  LIBRARY_OUTPUT_DIRECTORY_RELEASE ${CMAKE_CURRENT_SOURCE_DIR}/safedoor
  LIBRARY_OUTPUT_DIRECTORY_DEBUG ${CMAKE_CURRENT_SOURCE_DIR}/safedoor)
