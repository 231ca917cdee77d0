soty_app(soty-record main.cpp)
