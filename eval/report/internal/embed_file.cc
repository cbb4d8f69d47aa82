// embed_file IN OUT.cc NAMESPACE SYMBOL: writes a C++ source defining
//   extern const std::string_view SYMBOL;  // the bytes of IN
// so that a binary carries a text asset (the report page's script and styles, Chart.js)
// without reading it from disk at run time.
#include <cstdio>
#include <fstream>
#include <iterator>
#include <string>

int main(int argc, char** argv) {
  if (argc != 5) {
    std::fprintf(stderr, "usage: embed_file IN OUT.cc NAMESPACE SYMBOL\n");
    return 2;
  }
  std::ifstream in(argv[1], std::ios::binary);
  if (!in) {
    std::fprintf(stderr, "embed_file: cannot read %s\n", argv[1]);
    return 1;
  }
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::FILE* out = std::fopen(argv[2], "w");
  if (!out) {
    std::fprintf(stderr, "embed_file: cannot write %s\n", argv[2]);
    return 1;
  }
  std::fprintf(out, "#include <string_view>\nnamespace %s {\nnamespace {\nconst char kBytes[] = {",
               argv[3]);
  for (size_t i = 0; i < bytes.size(); ++i) {
    if (i % 24 == 0) std::fputc('\n', out);
    std::fprintf(out, "%d,", static_cast<signed char>(bytes[i]));
  }
  std::fprintf(out, "0};\n}  // namespace\nextern const std::string_view %s(kBytes, %zu);\n}\n",
               argv[4], bytes.size());
  return std::fclose(out) == 0 ? 0 : 1;
}
