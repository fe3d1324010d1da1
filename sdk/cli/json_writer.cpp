#include "json_writer.hpp"

#include <cmath>

namespace mlod::cli {

void JsonWriter::separator() {
    if (after_key_) {
        after_key_ = false;
        return;
    }
    if (!first_.empty()) {
        if (!first_.back()) std::fputc(',', out_);
        first_.back() = false;
    }
}

void JsonWriter::beginObject() { separator(); std::fputc('{', out_); first_.push_back(true); }
void JsonWriter::endObject() { first_.pop_back(); std::fputc('}', out_); }
void JsonWriter::beginArray() { separator(); std::fputc('[', out_); first_.push_back(true); }
void JsonWriter::endArray() { first_.pop_back(); std::fputc(']', out_); }

void JsonWriter::key(const char* name) {
    separator();
    writeString(name);
    std::fputc(':', out_);
    after_key_ = true;
}

void JsonWriter::value(const char* s) {
    if (!s) return null();
    separator();
    writeString(s);
}

void JsonWriter::writeString(const char* s) {
    std::fputc('"', out_);
    for (const unsigned char* p = reinterpret_cast<const unsigned char*>(s); *p; ++p) {
        switch (*p) {
            case '"': std::fputs("\\\"", out_); break;
            case '\\': std::fputs("\\\\", out_); break;
            case '\n': std::fputs("\\n", out_); break;
            case '\r': std::fputs("\\r", out_); break;
            case '\t': std::fputs("\\t", out_); break;
            default:
                if (*p < 0x20) std::fprintf(out_, "\\u%04x", *p);
                else std::fputc(*p, out_);
        }
    }
    std::fputc('"', out_);
}

void JsonWriter::value(double v) {
    separator();
    if (std::isfinite(v)) std::fprintf(out_, "%.9g", v);
    else std::fputs("null", out_);
}

void JsonWriter::value(int64_t v) { separator(); std::fprintf(out_, "%lld", static_cast<long long>(v)); }
void JsonWriter::value(bool v) { separator(); std::fputs(v ? "true" : "false", out_); }
void JsonWriter::null() { separator(); std::fputs("null", out_); }
void JsonWriter::finish() { std::fputc('\n', out_); }

}  // namespace mlod::cli
