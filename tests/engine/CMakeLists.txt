set(CMAKE_AUTOMOC ON)
marionette_add_test(test_urdf SOURCES test_urdf.cpp LIBS marionette_engine)
marionette_add_test(test_kinematics SOURCES test_kinematics.cpp LIBS marionette_engine)
marionette_add_test(test_allocations SOURCES test_allocations.cpp LIBS marionette_engine)
