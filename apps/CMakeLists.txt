add_subdirectory(record)
add_subdirectory(label)
add_subdirectory(train)
add_subdirectory(play)
