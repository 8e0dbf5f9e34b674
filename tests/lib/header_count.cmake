# Fails when HEADER pulls in more than MAX of histvs's own headers (the
# library's and the kernels'): what a user of the servo reads and compiles.
# Run by ctest: cmake -DCXX=... -DHEADER=... -DMAX=... -DINCLUDES="a;b" -P header_count.cmake
set(_flags "")
foreach(_dir IN LISTS INCLUDES)
  list(APPEND _flags "-I${_dir}")
endforeach()
file(WRITE "${CMAKE_CURRENT_BINARY_DIR}/header_count.cpp" "#include <${HEADER}>\n")
execute_process(COMMAND "${CXX}" -std=c++17 -M ${_flags} "${CMAKE_CURRENT_BINARY_DIR}/header_count.cpp"
                OUTPUT_VARIABLE _deps ERROR_VARIABLE _err RESULT_VARIABLE _rc)
if(NOT _rc EQUAL 0)
  message(FATAL_ERROR "${CXX} -M could not read ${HEADER}: ${_err}")
endif()
string(REGEX MATCHALL "include/histvs(_kernels)?/[A-Za-z0-9_]+\\.hpp" _own "${_deps}")
list(REMOVE_DUPLICATES _own)
list(LENGTH _own _count)
list(JOIN _own "\n  " _listed)
if(_count GREATER MAX)
  message(FATAL_ERROR "<${HEADER}> pulls in ${_count} of histvs's headers, more than ${MAX}:\n  ${_listed}")
endif()
message(STATUS "<${HEADER}> pulls in ${_count} of histvs's headers (at most ${MAX}):\n  ${_listed}")
