#include "io/checked_file_output.h"

#include <algorithm>
#include <cerrno>
#include <fcntl.h>
#include <unistd.h>

namespace inkplay::io {

CheckedFileOutput::CheckedFileOutput(const std::string& path) : IOProxy(path, Write)
{
    // Read and write: libtiff may read back what it wrote (its directory chain).
    m_fd = ::open(path.c_str(), O_RDWR | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
    if (m_fd < 0) {
        fail(errno);
        m_mode = Closed;
    }
}

CheckedFileOutput::~CheckedFileOutput()
{
    if (m_fd >= 0)
        ::close(m_fd);
}

void CheckedFileOutput::fail(int error)
{
    if (m_failure == 0)
        m_failure = error ? error : EIO;
}

size_t CheckedFileOutput::write(const void* buf, size_t size)
{
    const size_t done = pwrite(buf, size, m_pos);
    m_pos += int64_t(done);
    return done;
}

size_t CheckedFileOutput::pwrite(const void* buf, size_t size, int64_t offset)
{
    if (m_fd < 0)
        return 0;
    size_t done = 0;
    while (done < size) {  // (a short write continues; a failure is final)
        const ssize_t n = ::pwrite(m_fd, static_cast<const char*>(buf) + done, size - done, offset + int64_t(done));
        if (n < 0 && errno == EINTR)
            continue;
        if (n <= 0) {
            fail(n < 0 ? errno : ENOSPC);
            break;
        }
        done += size_t(n);
    }
    m_size = std::max(m_size, offset + int64_t(done));
    return done;
}

size_t CheckedFileOutput::read(void* buf, size_t size)
{
    const size_t done = pread(buf, size, m_pos);
    m_pos += int64_t(done);
    return done;
}

size_t CheckedFileOutput::pread(void* buf, size_t size, int64_t offset)
{
    if (m_fd < 0)
        return 0;
    ssize_t n;
    do
        n = ::pread(m_fd, buf, size, offset);
    while (n < 0 && errno == EINTR);
    return n > 0 ? size_t(n) : 0;
}

bool CheckedFileOutput::finish()
{
    if (m_fd >= 0) {
        if (::fsync(m_fd) != 0)  // a full disk shows up here at the latest (delayed allocation)
            fail(errno);
        if (::close(m_fd) != 0)  // (NFS reports some write failures only here)
            fail(errno);
        m_fd = -1;
        m_mode = Closed;
    }
    return m_failure == 0;
}

}  // namespace inkplay::io
