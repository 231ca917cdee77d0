# soty-record-full: every subcommand. soty-record: `sim` and `repair` in process, the others
# (which link OpenCV) through soty-record-full (apps/record/main.cpp, SOTY_RECORD_EXEC_FULL).
soty_app(soty-record-full main.cpp)
soty_app(soty-record main.cpp)
target_compile_definitions(soty-record PRIVATE SOTY_RECORD_EXEC_FULL)
