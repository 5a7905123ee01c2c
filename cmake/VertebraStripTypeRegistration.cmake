# cmake -DFILES=<A.cxx|B.cxx|...> -P VertebraStripTypeRegistration.cmake
#
# fastddsgen 2.3 (-typeobject) makes the constructor of every generated type
# call register<X>Types(), which re-adds all of the file's TypeObjects to Fast
# DDS's TypeObjectFactory (dozens of map insertions and TypeIdentifier
# comparisons): tens of microseconds for each sample constructed, nested
# members included, on both ends of every request. Vertebra registers every
# TypeObject once, before any participant exists
# (vertebra::service::detail::RegisterAllTypeObjects, called by Node::Create),
# so the constructor calls are removed from the generated type sources.
string(REPLACE "|" ";" files "${FILES}")
foreach(f ${files})
  file(READ "${f}" text)
  string(REGEX REPLACE "\n[ \t]*register[A-Za-z0-9_]*Types\\(\\);"
         "\n    // (TypeObjects: registered once by Node::Create)" stripped "${text}")
  if(NOT stripped STREQUAL text)
    file(WRITE "${f}" "${stripped}")
  endif()
  if(stripped MATCHES "\n[ \t]*register[A-Za-z0-9_]*Types\\(\\);")
    message(FATAL_ERROR "${f}: a TypeObject registration call was left in a constructor")
  endif()
endforeach()
