add_library(safedoor_runtime STATIC
  activity.cpp
  component.cpp
  deployment.cpp
  factory.cpp
  lockstep_executor.cpp
  value.cpp
  xml_reader.cpp)
target_include_directories(safedoor_runtime PUBLIC ${PROJECT_SOURCE_DIR}/components)
target_link_libraries(safedoor_runtime PUBLIC Eigen3::Eigen Threads::Threads PRIVATE tinyxml2::tinyxml2)
