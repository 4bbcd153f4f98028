#pragma once

#include <utility>

namespace pitwall::server {

// An owned file descriptor (RAII): closed in the destructor or by reset().
class FileDescriptor {
 public:
  FileDescriptor() = default;
  explicit FileDescriptor(int fd) : fd_(fd) {}
  ~FileDescriptor() { reset(); }
  FileDescriptor(const FileDescriptor&) = delete;
  FileDescriptor& operator=(const FileDescriptor&) = delete;
  FileDescriptor(FileDescriptor&& other) noexcept : fd_(std::exchange(other.fd_, -1)) {}
  FileDescriptor& operator=(FileDescriptor&& other) noexcept {
    if (this != &other) {
      reset();
      fd_ = std::exchange(other.fd_, -1);
    }
    return *this;
  }

  int get() const { return fd_; }
  bool valid() const { return fd_ >= 0; }
  void reset();

 private:
  int fd_ = -1;
};

// A pipe, both ends close-on-exec (a child gets an end only through dup2 onto 0-2).
struct Pipe {
  FileDescriptor read;
  FileDescriptor write;
  // Throws std::system_error when the process is out of descriptors.
  static Pipe open();
};

}  // namespace pitwall::server
