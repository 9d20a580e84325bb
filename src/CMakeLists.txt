# The layers, bottom up. Each folder's CMakeLists.txt declares its object library.
foreach(layer core calibration kinematics objects cell learning scene grasping planning sim bench experiment cli)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${layer}/CMakeLists.txt)
    add_subdirectory(${layer})
  endif()
endforeach()

# The one shared library an embedding program links: binpick::binpick.
get_property(_modules GLOBAL PROPERTY BINPICK_MODULES)
add_library(binpick SHARED binpick.cpp)
target_include_directories(binpick PRIVATE ${PROJECT_BINARY_DIR}/include)
add_library(binpick::binpick ALIAS binpick)
foreach(m IN LISTS _modules)
  target_link_libraries(binpick PRIVATE $<BUILD_INTERFACE:${m}>)
endforeach()
target_include_directories(binpick PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(binpick PUBLIC Eigen3::Eigen)
target_compile_features(binpick PUBLIC cxx_std_17)
set_target_properties(binpick PROPERTIES VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR})

add_executable(binpick_exe cli/main.cpp)
# The installed CLI finds the installed library next to it, wherever the prefix is.
set_target_properties(binpick_exe PROPERTIES OUTPUT_NAME binpick RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}
  INSTALL_RPATH "\$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
target_link_libraries(binpick_exe PRIVATE binpick)
target_include_directories(binpick_exe PRIVATE ${PROJECT_SOURCE_DIR}/src)

# --- install and export ----------------------------------------------------------------
include(CMakePackageConfigHelpers)
install(TARGETS binpick binpick_exe EXPORT binpickTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/include/binpick DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
  FILES_MATCHING PATTERN "*.h")
install(FILES ${PROJECT_BINARY_DIR}/include/binpick/version.h DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/binpick)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/robots ${PROJECT_SOURCE_DIR}/objects
  DESTINATION ${CMAKE_INSTALL_DATADIR}/binpick)
install(EXPORT binpickTargets NAMESPACE binpick:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/binpick)
set(BINPICK_PACKAGE_DATA_DIR ${CMAKE_INSTALL_DATADIR}/binpick)
configure_package_config_file(${PROJECT_SOURCE_DIR}/src/binpickConfig.cmake.in
  ${PROJECT_BINARY_DIR}/binpickConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/binpick
  PATH_VARS BINPICK_PACKAGE_DATA_DIR)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/binpickConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/binpickConfig.cmake ${PROJECT_BINARY_DIR}/binpickConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/binpick)
