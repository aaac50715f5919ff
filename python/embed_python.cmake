# cmake -DIN=file.py -DOUT=file.py.h -DNAME=kName -P embed_python.cmake
# Writes a C++ header holding the Python file IN as the string NAME and its path as NAME##File, so
# that the module runs the file's text without needing it beside the extension (python/CMakeLists.txt
# runs this at build time, whenever the .py file changes).
foreach(var IN ITEMS IN OUT NAME)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "embed_python.cmake needs -D${var}=...")
  endif()
endforeach()
file(READ "${IN}" text)
# a raw string literal ends at its delimiter: refuse a file that holds it rather than cut it short
set(delimiter "wmrpy")
string(FIND "${text}" ")${delimiter}\"" at)
if(NOT at EQUAL -1)
  message(FATAL_ERROR "${IN} contains )${delimiter}\", the end of the raw string that embeds it")
endif()
# the path as a C string literal
string(REPLACE "\\" "\\\\" path "${IN}")
string(REPLACE "\"" "\\\"" path "${path}")
set(header "// Generated from ${IN} by python/embed_python.cmake at build time: edit the .py file.
#pragma once

namespace wmrpy {

inline constexpr const char ${NAME}[] = R\"${delimiter}(${text})${delimiter}\";
inline constexpr const char ${NAME}File[] = \"${path}\";

}  // namespace wmrpy
")
file(WRITE "${OUT}" "${header}")
