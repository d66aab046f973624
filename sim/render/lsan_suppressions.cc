// LeakSanitizer suppressions for the programs that create OpenGL contexts (hexsim and
// the rendering tests), compiled into them only in sanitizer builds: Mesa's
// OSMesa/llvmpipe driver keeps a few small allocations until process exit that no API
// frees. Only allocations made inside the driver's own libraries are ignored. (A
// program's own source, not a library's: the sanitizer runtime's weak default would
// keep the linker from taking it out of an archive.)
extern "C" const char* __lsan_default_suppressions() {
  return "leak:libOSMesa.so\n"
         "leak:libgallium\n"
         "leak:libLLVM\n"
         "leak:libglapi.so\n";
}
