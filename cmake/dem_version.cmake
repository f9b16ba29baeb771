# Writes generated/dem_version.hpp with `git describe` of the source tree, run at every build
# (the dem_version target of CMakeLists.txt), so that a binary names the commit it was built
# from, not the one of its configure step. configure_file writes only when the text changes:
# a build at the same commit recompiles nothing.
# -DSOURCE_DIR=... -DOUTPUT=... -DPROJECT_VERSION=... -DGIT_EXECUTABLE=... (may be empty)
set(DEM_GIT_DESCRIBE "unknown")
if(GIT_EXECUTABLE)
  execute_process(COMMAND ${GIT_EXECUTABLE} describe --always --dirty WORKING_DIRECTORY ${SOURCE_DIR}
                  OUTPUT_VARIABLE DEM_GIT_DESCRIBE OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  if(NOT DEM_GIT_DESCRIBE)
    set(DEM_GIT_DESCRIBE "unknown")
  endif()
endif()
configure_file(${SOURCE_DIR}/src/version.hpp.in ${OUTPUT} @ONLY)
