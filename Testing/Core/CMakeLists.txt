# Unit and image tests of the kernel library (GoogleTest).
include(GoogleTest)
