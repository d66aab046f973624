// LeakSanitizer suppressions for the rendering tests (used only in sanitizer builds):
// Mesa's OSMesa/llvmpipe driver keeps a few small allocations until process exit that
// no API frees. Only allocations made inside the driver's own libraries are ignored.
extern "C" const char* __lsan_default_suppressions() {
  return "leak:libOSMesa.so\n"
         "leak:libgallium\n"
         "leak:libLLVM\n"
         "leak:libglapi.so\n";
}
