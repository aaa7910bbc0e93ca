# One folder per tutorial, each one program from start to end (docs/README.md, "Tutorials").
add_subdirectory(reach-loop)
