// A minimal streaming JSON writer for the CLI's --json output (no dependency).
#pragma once
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

namespace mlod::cli {

class JsonWriter {
public:
    explicit JsonWriter(std::FILE* out) : out_(out) {}
    void beginObject();
    void endObject();
    void beginArray();
    void endArray();
    void key(const char* name);
    void value(const char* s);  // null pointer -> JSON null
    void value(const std::string& s) { value(s.c_str()); }
    void value(double v);
    void value(int64_t v);
    void value(uint32_t v) { value(static_cast<int64_t>(v)); }
    void value(int32_t v) { value(static_cast<int64_t>(v)); }
    void value(bool v);
    void null();
    void finish();  // newline at the end of the document

private:
    void separator();
    void writeString(const char* s);
    std::FILE* out_;
    std::vector<bool> first_;  // one entry per open container
    bool after_key_ = false;
};

}  // namespace mlod::cli
