// A core header that includes a kernel: refused too.
#include "kernels/weight.hpp"
