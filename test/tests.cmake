# Unit, validation and stability tests (GoogleTest, registered with CTest by catkin).
# Labels: "unit", "validation", "stability". The default ctest run runs them all.
find_package(GTest REQUIRED)
