# Generates C++ headers for Aerie's LCM types. Run in script mode by the build:
#   cmake -DLCM_GEN=... -DOUT_DIR=... -DPACKAGE=... -DTYPES="a.lcm;b.lcm" -P lcm_generate.cmake
#
# Produces, under OUT_DIR:
#   PACKAGE/*.hpp        lcm-gen's C++ headers, hardened where lcm-gen trusts its input:
#                        - decoding: a variable-length array whose length field claims more
#                          elements than bytes remain is refused before it is allocated (each
#                          element encodes to at least one byte), so a corrupt length cannot make
#                          the decoder allocate gigabytes; a string must be NUL-terminated within
#                          the buffer with no NUL before its end;
#                        - encoding: an array shorter than its length field throws
#                          std::length_error instead of being read past its end;
#                        - in-class constants are constexpr (usable by reference).
#   PACKAGE/all_types.hpp  a type list of every message type and a name table of every constant
#                        declared in the .lcm files, so enums and their names are written once.

foreach(var LCM_GEN OUT_DIR PACKAGE TYPES)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "lcm_generate.cmake: ${var} is not set")
  endif()
endforeach()

set(raw_dir "${OUT_DIR}/.raw")
file(REMOVE_RECURSE "${raw_dir}")
file(MAKE_DIRECTORY "${raw_dir}")
execute_process(
  COMMAND "${LCM_GEN}" --cpp --cpp-hpath "${raw_dir}" ${TYPES}
  RESULT_VARIABLE rc
  OUTPUT_VARIABLE out
  ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "lcm-gen failed (${rc}):\n${out}\n${err}")
endif()

file(MAKE_DIRECTORY "${OUT_DIR}/${PACKAGE}")
set(helpers [=[
#ifndef AERIE_LCM_DETAIL
#define AERIE_LCM_DETAIL
#include <cstddef>
#include <cstring>
#include <stdexcept>
namespace aerie_lcm_detail {
// A string on the wire: a length that counts the terminating NUL, at most `left` bytes, and no
// NUL before the end (so the decoded string re-encodes to the same bytes).
inline bool valid_string(const char* p, int len, int left) {
  return len >= 1 && len <= left && std::memchr(p, 0, static_cast<std::size_t>(len)) == p + len - 1;
}
// The array's storage, after checking it holds the `n` elements its length field claims.
template <class V, class N>
inline auto* checked(V& v, N n) {
  if (n < 0 || v.size() < static_cast<std::size_t>(n)) {
    throw std::length_error("array holds fewer elements than its length field");
  }
  return v.data();
}
}  // namespace aerie_lcm_detail
#endif
]=])
file(GLOB headers "${raw_dir}/${PACKAGE}/*.hpp")
foreach(h IN LISTS headers)
  get_filename_component(name "${h}" NAME)
  file(READ "${h}" text)
  string(REGEX REPLACE
    "([ \t]*)this->([A-Za-z0-9_]+(\\[a[0-9]+\\])*)\\.resize\\(this->([A-Za-z0-9_]+)\\);"
    "\\1if (this->\\4 < 0 || this->\\4 > maxlen - pos) return -1;\n\\1this->\\2.resize(this->\\4);"
    text "${text}")
  string(REGEX REPLACE
    "if\\((__[A-Za-z0-9_]+_len__) > maxlen - pos\\) return -1;"
    "if (!aerie_lcm_detail::valid_string((const char*)buf + offset + pos, \\1, maxlen - pos)) return -1;"
    text "${text}")
  # Encoding reads exactly as many elements as the length field says: refuse (throw) when the
  # array holds fewer, instead of reading past its end.
  string(REGEX REPLACE
    "&this->([A-Za-z0-9_]+(\\[a[0-9]+\\])*)\\[0\\], this->([A-Za-z0-9_]+)\\)"
    "aerie_lcm_detail::checked(this->\\1, this->\\3), this->\\3)"
    text "${text}")
  string(REGEX REPLACE
    "this->([A-Za-z0-9_]+)\\[a([0-9]+)\\]\\._(encodeNoHash|getEncodedSizeNoHash)"
    "this->\\1.at(a\\2)._\\3"
    text "${text}")
  string(REPLACE "#include <lcm/lcm_coretypes.h>\n" "#include <lcm/lcm_coretypes.h>\n${helpers}" text "${text}")
  # In-class constants become constexpr (implicitly inline): usable by reference without an
  # out-of-class definition, e.g. in EXPECT_EQ or std::max.
  string(REGEX REPLACE "static const ([A-Za-z0-9_]+)([ \t]+)([A-Za-z0-9_]+) = "
    "static constexpr \\1\\2\\3 = " text "${text}")
  file(WRITE "${OUT_DIR}/${PACKAGE}/${name}.tmp" "${text}")
  file(COPY_FILE "${OUT_DIR}/${PACKAGE}/${name}.tmp" "${OUT_DIR}/${PACKAGE}/${name}" ONLY_IF_DIFFERENT)
  file(REMOVE "${OUT_DIR}/${PACKAGE}/${name}.tmp")
endforeach()
file(REMOVE_RECURSE "${raw_dir}")

# Type list and constant tables, read from the .lcm sources.
set(includes "")
set(type_names "")
set(tables "")
foreach(src IN LISTS TYPES)
  file(READ "${src}" lcm)
  string(REGEX REPLACE "//[^\n]*" "" lcm "${lcm}")
  string(REGEX MATCH "struct[ \t\r\n]+([A-Za-z0-9_]+)" _ "${lcm}")
  set(type "${CMAKE_MATCH_1}")
  if(type STREQUAL "")
    message(FATAL_ERROR "${src}: no struct found")
  endif()
  string(APPEND includes "#include \"${PACKAGE}/${type}.hpp\"\n")
  list(APPEND type_names "${PACKAGE}::${type}")
  string(REGEX MATCHALL "const[ \t\r\n]+[A-Za-z0-9_]+[ \t\r\n]+[^;]+;" decls "${lcm}")
  set(entries "")
  set(count 0)
  foreach(decl IN LISTS decls)
    string(REGEX REPLACE "^const[ \t\r\n]+[A-Za-z0-9_]+[ \t\r\n]+" "" decl "${decl}")
    string(REGEX REPLACE "[ \t\r\n;]" "" decl "${decl}")
    string(REPLACE "," ";" pairs "${decl}")
    foreach(pair IN LISTS pairs)
      string(REGEX MATCH "^([A-Za-z0-9_]+)=(-?[0-9]+)$" _ "${pair}")
      if(CMAKE_MATCH_1 STREQUAL "")
        message(FATAL_ERROR "${src}: cannot read constant '${pair}'")
      endif()
      string(APPEND entries "      {\"${CMAKE_MATCH_1}\", ${CMAKE_MATCH_2}},\n")
      math(EXPR count "${count} + 1")
    endforeach()
  endforeach()
  if(count GREATER 0)
    string(APPEND tables
      "template <>\nstruct Constants<${PACKAGE}::${type}> {\n"
      "  static constexpr std::array<Constant, ${count}> entries{{\n${entries}  }};\n};\n\n")
  endif()
endforeach()
list(JOIN type_names ",\n    " type_list)

file(WRITE "${OUT_DIR}/${PACKAGE}/all_types.hpp.tmp"
"// Generated by cmake/lcm_generate.cmake from protocol/msgs/*.lcm. Do not edit.
#pragma once

#include <array>
#include <cstdint>
#include <string_view>
#include <tuple>

${includes}
namespace ${PACKAGE} {

// Every message type of the package.
using AllTypes = std::tuple<
    ${type_list}>;

// A constant declared in a type's .lcm file.
struct Constant {
  std::string_view name;
  std::int64_t value;
};

// Constants<T>::entries lists the constants of T in declaration order; types without constants
// have no specialisation.
template <class T>
struct Constants;

${tables}}  // namespace ${PACKAGE}
")
file(COPY_FILE "${OUT_DIR}/${PACKAGE}/all_types.hpp.tmp" "${OUT_DIR}/${PACKAGE}/all_types.hpp" ONLY_IF_DIFFERENT)
file(REMOVE "${OUT_DIR}/${PACKAGE}/all_types.hpp.tmp")
