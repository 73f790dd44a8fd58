#pragma once
// A linked GLSL program that owns its GL name. Compile and link failures throw
// luxgrid::RuntimeError carrying the driver's log, so a shader typo is reported, not drawn black.
#include <epoxy/gl.h>

#include <string>

namespace luxgrid::viewer {

class GlProgram {
 public:
  GlProgram(const std::string& name, const std::string& vertex_source, const std::string& fragment_source);
  ~GlProgram();
  GlProgram(const GlProgram&) = delete;
  GlProgram& operator=(const GlProgram&) = delete;

  GLuint id() const { return program_; }
  /// Location of a uniform (-1 when the linker optimised it away, which GL ignores).
  GLint uniform(const char* name) const { return glGetUniformLocation(program_, name); }

 private:
  GLuint program_ = 0;
};

}  // namespace luxgrid::viewer
