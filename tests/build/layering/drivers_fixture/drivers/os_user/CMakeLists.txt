# fixture: a host-only driver
ftskill_driver(os_user HOST_ONLY
  SOURCES os_user.cpp)
