add_subdirectory(irad)
add_subdirectory(host)
