soty_app(soty-train main.cpp)
