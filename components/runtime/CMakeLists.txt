add_library(safedoor_runtime STATIC
  activity.cpp
  component.cpp
  deployment.cpp
  factory.cpp
  lockstep_executor.cpp
  source_tree.cpp
  value.cpp
  xml_reader.cpp)
target_include_directories(safedoor_runtime PUBLIC ${PROJECT_SOURCE_DIR}/components)
target_link_libraries(safedoor_runtime PUBLIC Eigen3::Eigen Threads::Threads PRIVATE tinyxml2::tinyxml2)
# source_path(): the default root of models/ and deployment/ when $SAFEDOOR_SOURCE_DIR is not set.
set_source_files_properties(source_tree.cpp PROPERTIES COMPILE_DEFINITIONS SAFEDOOR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
