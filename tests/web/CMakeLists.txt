# The web view (src/workflows/dtg/web, `dtgcal serve`): its handlers through cpp-httplib's client
# on loopback, with archives built by the real dtgcal; and a signed-in approval in headless
# Chromium with screenshots of every page (browser_test.py: the DevTools protocol over
# --remote-debugging-pipe, Python's standard library only).
dtg_add_test(web_server_test SOURCES web_server_test.cc
  LIBS dtg_web dtg_report SQLite::SQLite3 PkgConfig::HTTPLIB)

find_program(DTG_CHROMIUM NAMES chromium chromium-browser google-chrome)
if(DTG_CHROMIUM)
  add_test(NAME web_browser
           COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/browser_test.py --dtgcal $<TARGET_FILE:dtgcal>
                   --root ${CMAKE_SOURCE_DIR} --chromium ${DTG_CHROMIUM}
                   --shots ${CMAKE_BINARY_DIR}/tests/web-screenshots)
  set_tests_properties(web_browser PROPERTIES TIMEOUT 600)
endif()

# On a PostgreSQL archive: the database's logins sign in, their grants decide (label pg).
dtg_add_test(web_pg_signin_test SOURCES web_pg_signin_test.cc
  LIBS dtg_web dtg_report dtg_hw PkgConfig::HTTPLIB PG)
