# Doxygen input filter (cmake/Doxyfile.in): a parameter named x_arg, the argument as given before detail::vector3_arg
# turns it into a Vector3, is documented as x.
s/\b([a-z][a-z0-9_]*)_arg\b/\1/g
