soty_app(soty-label main.cpp)
