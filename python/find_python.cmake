# Finds what the Python module needs (docs/python.md): the interpreter, its headers, NumPy and
# pybind11. The interpreter is Debian's /usr/bin/python3 when it exists (another python3 first on
# PATH, e.g. pyenv's, has no python3-numpy); -DPython3_EXECUTABLE=... chooses another. Missing
# pieces turn the module off with a note; the rest of the build does not change.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The Python the terrainfo module is for")
endif()
find_package(Python3 COMPONENTS Interpreter Development.Module NumPy)
set(TERRAINFO_PYTHON_MODULE OFF)
if(Python3_Interpreter_FOUND AND Python3_Development.Module_FOUND AND Python3_NumPy_FOUND)
  find_package(pybind11 2.6 CONFIG QUIET)
  if(pybind11_FOUND)
    set(TERRAINFO_PYTHON_MODULE ON)
  endif()
endif()
if(TERRAINFO_PYTHON_MODULE)
  # The module links the project's static libraries into a shared object.
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)
  message(STATUS "terrainfo Python module: on (${Python3_EXECUTABLE}, Python ${Python3_VERSION}, "
                 "pybind11 ${pybind11_VERSION})")
else()
  message(STATUS "terrainfo Python module: off (needs Python 3 with NumPy, its headers and "
                 "pybind11: apt-get install python3-dev python3-numpy pybind11-dev)")
endif()
