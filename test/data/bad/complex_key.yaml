# Loader test robot (test/model/bad_input_test.cpp): a list used as a top-level key
? [urdf, base_link]
: good.urdf
