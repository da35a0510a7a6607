#pragma once
/// \file checked_file_output.h
/// An OIIO IOProxy that writes a new file through unbuffered, checked pwrite(2) calls
/// and remembers the first failure. Image libraries do not always report a failed
/// write: OpenEXR's close can lose the failed write of its last chunk or of its offset
/// table (a full disk), and OIIO's own file proxy buffers through stdio, whose failures
/// at fclose go unreported. With this proxy a frame is known to be whole on the device
/// once finish() (fsync, close) succeeds and no write failed.

#include <OpenImageIO/filesystem.h>

#include <cstdint>
#include <string>

namespace inkplay::io {

class CheckedFileOutput final : public OIIO::Filesystem::IOProxy {
public:
    /// Creates (or truncates) `path` for writing; a failure is kept for failure().
    explicit CheckedFileOutput(const std::string& path);
    ~CheckedFileOutput() override;
    CheckedFileOutput(const CheckedFileOutput&) = delete;
    CheckedFileOutput& operator=(const CheckedFileOutput&) = delete;

    const char* proxytype() const override { return "inkplay-checked-file"; }
    size_t write(const void* buf, size_t size) override;
    size_t pwrite(const void* buf, size_t size, int64_t offset) override;
    size_t read(void* buf, size_t size) override;
    size_t pread(void* buf, size_t size, int64_t offset) override;
    size_t size() const override { return size_t(m_size); }

    /// fsync(2) and close(2), each checked: true when every byte written is on the
    /// device. After it the proxy is closed.
    bool finish();
    /// The errno of the first failure (open, a write, fsync or close), 0 if none.
    int failure() const { return m_failure; }

private:
    void fail(int error);
    int m_fd = -1;
    int m_failure = 0;
    int64_t m_size = 0;
};

}  // namespace inkplay::io
