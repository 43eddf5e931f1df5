// Offscreen GL through OSMesa (llvmpipe), loaded with dlopen so that no binary links
// libOSMesa: the GUI starts on machines without it, and headless runs need no display.
// The only file that includes GL/osmesa.h (it drags in GL/gl.h prototypes).
// glcorearb.h (through context_backends.h) must come first: GL/gl.h would hide its typedefs.
#include "context_backends.h"
#include <GL/osmesa.h>
#include <dlfcn.h>

#include <vector>

namespace lineloc::render {
namespace {

struct OsmesaLibrary {
  void* handle = nullptr;
  decltype(&OSMesaCreateContextAttribs) create_context_attribs = nullptr;
  decltype(&OSMesaMakeCurrent) make_current = nullptr;
  decltype(&OSMesaDestroyContext) destroy_context = nullptr;
  decltype(&OSMesaGetProcAddress) get_proc_address = nullptr;
};

// Loaded once per process and never unloaded (Mesa keeps global state).
const OsmesaLibrary* LoadOsmesa(std::string* error) {
  static OsmesaLibrary library;
  static std::string load_error;
  static bool tried = false;
  if (!tried) {
    tried = true;
    for (const char* name : {"libOSMesa.so.8", "libOSMesa.so"}) {
      library.handle = dlopen(name, RTLD_NOW | RTLD_LOCAL);
      if (library.handle) break;
    }
    if (!library.handle) {
      load_error = "cannot load libOSMesa.so.8 for headless rendering (install libosmesa6): " +
                   std::string(dlerror());
    } else {
      library.create_context_attribs = reinterpret_cast<decltype(library.create_context_attribs)>(
          dlsym(library.handle, "OSMesaCreateContextAttribs"));
      library.make_current = reinterpret_cast<decltype(library.make_current)>(
          dlsym(library.handle, "OSMesaMakeCurrent"));
      library.destroy_context = reinterpret_cast<decltype(library.destroy_context)>(
          dlsym(library.handle, "OSMesaDestroyContext"));
      library.get_proc_address = reinterpret_cast<decltype(library.get_proc_address)>(
          dlsym(library.handle, "OSMesaGetProcAddress"));
      if (!library.create_context_attribs || !library.make_current || !library.destroy_context ||
          !library.get_proc_address) {
        load_error = "libOSMesa lacks OSMesaCreateContextAttribs (Mesa >= 11 needed)";
      }
    }
  }
  if (!load_error.empty()) {
    if (error) *error = load_error;
    return nullptr;
  }
  return &library;
}

void* OsmesaProcAddress(const char* name) {
  const OsmesaLibrary* library = LoadOsmesa(nullptr);
  return library ? reinterpret_cast<void*>(library->get_proc_address(name)) : nullptr;
}

class OsmesaContext final : public Context {
 public:
  OsmesaContext(const OsmesaLibrary* library, OSMesaContext context, int width, int height)
      : library_(library),
        context_(context),
        width_(width),
        height_(height),
        buffer_(static_cast<size_t>(width) * height * 4) {}
  ~OsmesaContext() override { library_->destroy_context(context_); }

  const char* backend() const override { return "osmesa"; }
  GlProcAddress ProcAddress() const override { return &OsmesaProcAddress; }
  bool MakeCurrent(std::string* error) override {
    if (!library_->make_current(context_, buffer_.data(), GL_UNSIGNED_BYTE, width_, height_)) {
      if (error) *error = "OSMesaMakeCurrent failed";
      return false;
    }
    return LoadGlFunctions(&OsmesaProcAddress, error);
  }
  void FramebufferSize(int* width, int* height) const override {
    *width = width_;
    *height = height_;
  }

 private:
  const OsmesaLibrary* library_;
  OSMesaContext context_;
  int width_, height_;
  std::vector<unsigned char> buffer_;  // the default framebuffer, RGBA8
};

}  // namespace

std::unique_ptr<Context> CreateOsmesaContext(const ContextOptions& options, std::string* error) {
  const OsmesaLibrary* library = LoadOsmesa(error);
  if (!library) return nullptr;
  const int attributes[] = {OSMESA_FORMAT,
                            OSMESA_RGBA,
                            OSMESA_DEPTH_BITS,
                            24,
                            OSMESA_STENCIL_BITS,
                            0,
                            OSMESA_ACCUM_BITS,
                            0,
                            OSMESA_PROFILE,
                            OSMESA_CORE_PROFILE,
                            OSMESA_CONTEXT_MAJOR_VERSION,
                            3,
                            OSMESA_CONTEXT_MINOR_VERSION,
                            3,
                            0};
  OSMesaContext raw = library->create_context_attribs(attributes, nullptr);
  if (!raw) {
    if (error) *error = "OSMesaCreateContextAttribs could not create a GL 3.3 core context";
    return nullptr;
  }
  auto context = std::make_unique<OsmesaContext>(library, raw, options.width, options.height);
  if (!context->MakeCurrent(error)) return nullptr;
  return context;
}

}  // namespace lineloc::render
