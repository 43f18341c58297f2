# The dashboard server: the HTTP/WebSocket transport and the dashboard on a real ground station,
# both over real sockets on 127.0.0.1 (raw_http: a client that sends malformed bytes too).
aerie_test(web_test
  SOURCES
    dashboard_test.cpp
    http_server_test.cpp
    raw_http.cpp
  LIBS aerie_web)
