soty_app(soty-play main.cpp)
