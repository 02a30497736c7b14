#include "osmesa_api.h"

#include <dlfcn.h>

#include <cstdlib>
#include <map>
#include <memory>
#include <mutex>
#include <string>

#include "vantage/core/error.h"

namespace vantage::sim::internal {
namespace {

// dlsym returns void*; POSIX guarantees it converts to a function pointer.
template <typename Function>
void Resolve(void* handle, const char* name, const std::string& library, Function* out) {
  *out = reinterpret_cast<Function>(dlsym(handle, name));
  VANTAGE_THROW_UNLESS(*out != nullptr,
                       "OSMesa: " << library << " is not a usable libOSMesa: it has no " << name
                                  << "; install libosmesa6 or point " << kOsMesaLibraryVariable
                                  << " at libOSMesa.so.8");
}

std::unique_ptr<OsMesaApi> Load(const std::string& library) {
  // llvmpipe reads LP_NUM_THREADS once, when the first context creates its screen. With 0 it
  // rasterises on the calling thread at glFinish: no hand-off to worker threads, which costs more
  // than it saves on frames this small (measured: clear + read 0.16 ms with 0, 0.34 ms with 1).
  setenv("LP_NUM_THREADS", "0", /*overwrite=*/0);

  // RTLD_LOCAL keeps Mesa's gl* symbols out of the global namespace, so nothing else in the
  // process binds to them by accident. Never dlclose'd: Mesa's LLVM back end cannot be unloaded.
  void* handle = dlopen(library.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (handle == nullptr) {
    const char* reason = dlerror();
    VANTAGE_THROW_UNLESS(handle != nullptr,
                         "OSMesa (off-screen OpenGL) is not available: cannot load "
                             << library << ": " << (reason != nullptr ? reason : "unknown error")
                             << "; install libosmesa6 (Debian/Ubuntu) or set "
                             << kOsMesaLibraryVariable << " to the path of libOSMesa.so.8");
  }

  auto api = std::make_unique<OsMesaApi>();
  api->library = library;
  Resolve(handle, "OSMesaCreateContextExt", library, &api->CreateContextExt);
  Resolve(handle, "OSMesaDestroyContext", library, &api->DestroyContext);
  Resolve(handle, "OSMesaMakeCurrent", library, &api->MakeCurrent);
  OSMESAproc (*get_proc_address)(const char*) = nullptr;
  Resolve(handle, "OSMesaGetProcAddress", library, &get_proc_address);

  // The GL functions come from OSMesa's own dispatch (not dlsym), as OSMesa documents: they are
  // then the ones bound to OSMesa contexts even if another libGL is in the process.
#define VANTAGE_GL_RESOLVE(name, ret, params)                                                 \
  api->name = reinterpret_cast<decltype(api->name)>(get_proc_address("gl" #name));            \
  VANTAGE_THROW_UNLESS(api->name != nullptr, "OSMesa: " << library << " provides no gl" #name \
                                                        << " (OSMesaGetProcAddress)");
  VANTAGE_GL_FUNCTIONS(VANTAGE_GL_RESOLVE)
#undef VANTAGE_GL_RESOLVE
  return api;
}

}  // namespace

const OsMesaApi& LoadOsMesa() {
  const char* variable = std::getenv(kOsMesaLibraryVariable);
  const std::string library =
      (variable != nullptr && variable[0] != '\0') ? variable : kDefaultOsMesaLibrary;

  // Entries are never erased, so the references handed out stay valid for the process.
  static std::mutex mutex;
  static std::map<std::string, std::unique_ptr<OsMesaApi>>* loaded =
      new std::map<std::string, std::unique_ptr<OsMesaApi>>();  // never destroyed: see above
  std::lock_guard<std::mutex> lock(mutex);
  auto found = loaded->find(library);
  if (found != loaded->end()) return *found->second;
  std::unique_ptr<OsMesaApi> api = Load(library);  // throws, caching nothing, on failure
  return *loaded->emplace(library, std::move(api)).first->second;
}

}  // namespace vantage::sim::internal
