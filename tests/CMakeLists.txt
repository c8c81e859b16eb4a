find_package(GTest REQUIRED)
include(GoogleTest)
# One test executable per module: tests/<module>/*.cpp -> test_<module>.
foreach(module core camera devices sim markers kinematics calibration capture estimation report pipeline readers cli)
  file(GLOB test_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/*.cpp)
  if(test_srcs)
    # Suites that serve a fake GigE Vision camera own UDP port 3956 on 127.0.0.1 while they run.
    set(lock "")
    if(module STREQUAL "devices" OR module STREQUAL "capture")
      set(lock LOCK gige_loopback_3956)
    endif()
    armcal_test(test_${module} SOURCES ${test_srcs} DEPS armcal::armcal ${lock})
    target_include_directories(test_${module} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  endif()
endforeach()
# CLI tests run the built tool; they need it built first (test_devices runs `armcal sources` and
# `armcal track` against the fake camera it serves; test_capture runs capture on the simulated rig).
foreach(t test_cli test_devices test_capture)
  if(TARGET ${t})
    add_dependencies(${t} armcal_cli)
    target_compile_definitions(${t} PRIVATE ARMCAL_EXE="$<TARGET_FILE:armcal_cli>")
  endif()
endforeach()
# The README's step-by-step block, run as written in an empty folder with the built armcal first on
# PATH (scripts/readme-steps.sh): it fails when any command of the block fails.
add_test(NAME readme_steps
  COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/readme-steps.sh $<TARGET_FILE_DIR:armcal_cli> ${PROJECT_SOURCE_DIR}/README.md)
set_tests_properties(readme_steps PROPERTIES TIMEOUT 1500)
# The workbook test reads the .xlsx (a zip) back with zlib, independently of libxlsxwriter.
if(TARGET test_report)
  find_package(ZLIB REQUIRED)
  target_link_libraries(test_report PRIVATE ZLIB::ZLIB)
endif()
# test_kinematics compares URDF chains with Orocos KDL (Debian liborocos-kdl-dev) built from
# urdfdom's parse of the same file, an independent reference; skipped cleanly without KDL.
if(TARGET test_kinematics)
  target_link_libraries(test_kinematics PRIVATE PkgConfig::URDFDOM GTest::gmock)
  find_package(orocos_kdl QUIET)
  if(orocos_kdl_FOUND)
    target_include_directories(test_kinematics PRIVATE ${orocos_kdl_INCLUDE_DIRS})
    target_link_libraries(test_kinematics PRIVATE ${orocos_kdl_LIBRARIES})
    target_compile_definitions(test_kinematics PRIVATE ARMCAL_HAVE_KDL=1)
  endif()
endif()
