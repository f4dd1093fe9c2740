geotet_add_tool(geo-conform main.cpp)
