# Helpers shared by every target of the project.

option(HS_WERROR "Treat warnings in our own code as errors" OFF)

# Warnings for our own code. Third-party headers come in as SYSTEM includes and stay quiet.
function(hs_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow=local
                                           -Wnon-virtual-dtor -Wno-psabi
                                           -Wno-missing-field-initializers)
  if(HS_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()

# Collects every library name reachable from `target` through its link interface.
function(_hs_collect_links target out_var)
  set(seen "")
  set(queue ${target})
  while(queue)
    list(POP_FRONT queue item)
    if(item IN_LIST seen)
      continue()
    endif()
    list(APPEND seen ${item})
    if(TARGET ${item})
      get_target_property(aliased ${item} ALIASED_TARGET)
      if(aliased)
        list(APPEND queue ${aliased})
      endif()
      foreach(prop LINK_LIBRARIES INTERFACE_LINK_LIBRARIES)
        get_target_property(libs ${item} ${prop})
        if(libs)
          foreach(lib IN LISTS libs)
            string(REGEX REPLACE "^\\$<LINK_ONLY:(.*)>$" "\\1" lib "${lib}")
            list(APPEND queue "${lib}")
          endforeach()
        endif()
      endforeach()
    endif()
  endwhile()
  set(${out_var} ${seen} PARENT_SCOPE)
endfunction()

# Fails the configure when `target` (transitively) links anything whose name matches one of the
# case-insensitive `patterns`: this is how core/ is kept free of GL, GLFW and Paho.
function(hs_forbid_links target patterns)
  _hs_collect_links(${target} links)
  foreach(lib IN LISTS links)
    string(TOLOWER "${lib}" lower)
    get_filename_component(name "${lower}" NAME)
    foreach(pattern IN LISTS patterns)
      string(TOLOWER "${pattern}" p)
      if(name MATCHES "(^|[^a-z])(lib)?${p}([^a-z]|$)")
        message(FATAL_ERROR "${target} must not link '${lib}' (matches forbidden '${pattern}'): "
                            "core/ stays free of GL, GLFW and Paho")
      endif()
    endforeach()
  endforeach()
endfunction()
