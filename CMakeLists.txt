cmake_minimum_required(VERSION 3.0.2)
project(kidnap_recovery)

find_package(catkin REQUIRED)
catkin_python_setup()
catkin_package()

# The package's venv (`make setup`: requirements.txt's OpenCV and numpy), where it exists when
# catkin configures, runs the scripts of the devel space: on Noetic /usr/bin/python3 has Ubuntu
# 20.04's OpenCV 4.2, without SIFT_create or USAC. A directory variable: other packages keep theirs.
if(EXISTS ${PROJECT_SOURCE_DIR}/.venv/bin/python3)
  set(PYTHON_EXECUTABLE ${PROJECT_SOURCE_DIR}/.venv/bin/python3)
endif()
file(GLOB KIDNAP_RECOVERY_SCRIPTS ${PROJECT_SOURCE_DIR}/scripts/*)
catkin_install_python(PROGRAMS ${KIDNAP_RECOVERY_SCRIPTS}
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

install(DIRECTORY launch config rviz
  DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  # Debian ships rostest's CMake macros in librostest-dev but, on some releases, without
  # rostestConfig.cmake; fall back to the macros file itself so the tests still register.
  find_package(rostest QUIET)
  if(NOT rostest_FOUND)
    find_file(ROSTEST_EXTRAS rostest-extras.cmake
      PATHS /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/cmake/rostest /opt/ros/noetic/share/rostest/cmake
      NO_DEFAULT_PATH)
    if(ROSTEST_EXTRAS)
      include(${ROSTEST_EXTRAS})
      set(rostest_FOUND TRUE)
    endif()
  endif()
  if(rostest_FOUND)
    file(GLOB KIDNAP_RECOVERY_ROSTESTS RELATIVE ${PROJECT_SOURCE_DIR} test/rostest/*.test)
    foreach(T ${KIDNAP_RECOVERY_ROSTESTS})
      # "requires: pkg ..." opening a test's comment: registered only where those are found
      file(STRINGS ${PROJECT_SOURCE_DIR}/${T} REQUIRES REGEX "requires:" LIMIT_COUNT 1)
      set(MISSING "")
      if(REQUIRES)
        string(REGEX REPLACE ".*requires:[ ]*" "" REQUIRES "${REQUIRES}")
        separate_arguments(REQUIRES)
        foreach(P ${REQUIRES})
          find_package(${P} QUIET)
          if(NOT ${P}_FOUND)
            list(APPEND MISSING ${P})
          endif()
        endforeach()
      endif()
      if(MISSING)
        message(WARNING "SKIPPED ${T}: not found: ${MISSING}")
      else()
        add_rostest(${T})
      endif()
    endforeach()
  else()
    message(WARNING "rostest not found: integration tests are not registered")
  endif()
endif()
