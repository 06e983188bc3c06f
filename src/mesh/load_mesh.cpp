#include "graspq/mesh/load_mesh.h"

#include "graspq/input_file.h"

#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <poll.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <assimp/Importer.hpp>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstring>
#include <fstream>
#include <new>
#include <sstream>

#include "graspq/mesh/mesh_readers.h"

#if defined(__SANITIZE_ADDRESS__)
#define GRASPQ_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define GRASPQ_ASAN 1
#endif
#endif

namespace graspq {
namespace {

std::string lowercase(std::string text) {
  std::transform(text.begin(), text.end(), text.begin(), [](unsigned char c) { return std::tolower(c); });
  return text;
}

std::string readFile(const std::filesystem::path& path) {
  const std::string file = path.string();
  std::error_code error;
  std::ifstream in = openInputFile(path, "mesh file");
  const auto size = std::filesystem::file_size(path, error);
  if (!error && std::filesystem::is_regular_file(path, error)) {
    std::string data(static_cast<std::size_t>(size), '\0');
    if (!in.read(data.data(), static_cast<std::streamsize>(size))) throw InputError(file + ": cannot read the file");
    return data;
  }
  std::ostringstream buffer;  // not a regular file (a pipe): read to its end
  buffer << in.rdbuf();
  return std::move(buffer).str();
}

// --------------------------------------------------------------------------- assimp, guarded

/// The child's answer: 'M' and the mesh, or 'E' and a message.
void writeAll(int fd, const void* data, std::size_t size) {
  const char* bytes = static_cast<const char*>(data);
  while (size > 0) {
    const ssize_t written = ::write(fd, bytes, size);
    if (written < 0 && errno == EINTR) continue;
    if (written <= 0) _exit(4);
    bytes += written;
    size -= static_cast<std::size_t>(written);
  }
}

/// Runs in the child: imports with assimp, joins and fan-triangulates, writes the result.
[[noreturn]] void importInChild(const std::string& file, int fd) {
  try {
    Assimp::Importer importer;
    // No joining or triangulation by assimp: graspq joins exactly and fan-triangulates itself.
    const aiScene* scene = importer.ReadFile(file, aiProcess_PreTransformVertices);
    if (scene == nullptr) {
      const std::string error = importer.GetErrorString();
      if (error.find("bad_alloc") != std::string::npos) throw std::bad_alloc();  // assimp caught it
      throw InputError(error);
    }
    MeshBuilder builder;
    std::uint64_t skipped = 0;
    std::vector<int> ids, corners;
    for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
      const aiMesh* mesh = scene->mMeshes[m];
      ids.assign(mesh->mNumVertices, 0);
      for (unsigned v = 0; v < mesh->mNumVertices; ++v) {
        const aiVector3D& p = mesh->mVertices[v];
        if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) {
          throw InputError("mesh " + std::to_string(m) + " vertex " + std::to_string(v) + " is not finite");
        }
        ids[v] = builder.addVertex(p.x, p.y, p.z);
      }
      for (unsigned f = 0; f < mesh->mNumFaces; ++f) {
        const aiFace& face = mesh->mFaces[f];
        if (face.mNumIndices < 3) {
          ++skipped;
          continue;
        }
        corners.clear();
        for (unsigned k = 0; k < face.mNumIndices; ++k) {
          if (face.mIndices[k] >= mesh->mNumVertices) throw InputError("face index out of range");
          corners.push_back(ids[face.mIndices[k]]);
        }
        builder.addPolygon(corners);
      }
    }
    const TriangleMesh mesh = builder.build();
    const std::uint64_t header[3] = {static_cast<std::uint64_t>(mesh.vertices.rows()),
                                     static_cast<std::uint64_t>(mesh.triangles.rows()), skipped};
    writeAll(fd, "M", 1);
    writeAll(fd, header, sizeof header);
    writeAll(fd, mesh.vertices.data(), sizeof(double) * static_cast<std::size_t>(mesh.vertices.size()));
    writeAll(fd, mesh.triangles.data(), sizeof(int) * static_cast<std::size_t>(mesh.triangles.size()));
    _exit(0);
  } catch (const std::bad_alloc&) {
    writeAll(fd, "A", 1);
  } catch (const std::exception& e) {
    writeAll(fd, "E", 1);
    writeAll(fd, e.what(), std::strlen(e.what()));
  } catch (...) {
    writeAll(fd, "E", 1);
    writeAll(fd, "unknown failure", 15);
  }
  _exit(0);
}

/// Bytes of address space this process maps now (the child starts with as much).
std::size_t mappedBytes() {
  std::ifstream statm("/proc/self/statm");
  std::size_t pages = 0;
  statm >> pages;
  return pages * static_cast<std::size_t>(::sysconf(_SC_PAGESIZE));
}

LoadedMesh readWithAssimp(const std::filesystem::path& path, const MeshLoadOptions& options) {
  const std::string file = path.string();
  {
    openInputFile(path, "mesh file");
    std::error_code error;
    if (std::filesystem::file_size(path, error) == 0 && !error) throw InputError(file + ": file is empty");
  }
  int fds[2];
  if (::pipe(fds) != 0) throw InputError(file + ": cannot start the assimp import (pipe: " + std::strerror(errno) + ")");
  [[maybe_unused]] const std::size_t limit = options.assimp_memory_mib == 0 ? 0 : mappedBytes() + (options.assimp_memory_mib << 20);
  const pid_t child = ::fork();
  if (child < 0) {
    ::close(fds[0]);
    ::close(fds[1]);
    throw InputError(file + ": cannot start the assimp import (fork: " + std::strerror(errno) + ")");
  }
  if (child == 0) {
    ::close(fds[0]);
#ifndef GRASPQ_ASAN  // ASan reserves terabytes of shadow address space: no address-space limit there
    if (limit > 0) {
      const rlimit memory{limit, limit};
      ::setrlimit(RLIMIT_AS, &memory);
    }
#endif
    const auto cpu = static_cast<rlim_t>(std::ceil(std::max(options.assimp_time_limit_s, 0.0))) + 1;
    const rlimit seconds{cpu, cpu + 1};
    ::setrlimit(RLIMIT_CPU, &seconds);
    importInChild(file, fds[1]);
  }
  ::close(fds[1]);
  std::string answer;
  bool timed_out = false;
  {
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(options.assimp_time_limit_s);
    char buffer[65536];
    while (true) {
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
      if (left.count() <= 0) {
        timed_out = true;
        break;
      }
      pollfd poll_fd{fds[0], POLLIN, 0};
      const int ready = ::poll(&poll_fd, 1, static_cast<int>(std::min<long long>(left.count(), 1000)));
      if (ready < 0 && errno == EINTR) continue;
      if (ready == 0) continue;
      const ssize_t got = ::read(fds[0], buffer, sizeof buffer);
      if (got < 0 && errno == EINTR) continue;
      if (got <= 0) break;
      answer.append(buffer, static_cast<std::size_t>(got));
    }
  }
  ::close(fds[0]);
  if (timed_out) ::kill(child, SIGKILL);
  int status = 0;
  while (::waitpid(child, &status, 0) < 0 && errno == EINTR) {
  }
  const std::string by_assimp = file + ": assimp (which reads this format) ";
  if (timed_out || (WIFSIGNALED(status) && (WTERMSIG(status) == SIGXCPU))) {
    std::ostringstream seconds;
    seconds << options.assimp_time_limit_s;
    throw InputError(by_assimp + "did not finish within " + seconds.str() +
                     " s and was stopped (MeshLoadOptions::assimp_time_limit_s)");
  }
  if (WIFSIGNALED(status)) {
    throw InputError(by_assimp + "crashed on this file (signal " + std::to_string(WTERMSIG(status)) + ", " +
                     strsignal(WTERMSIG(status)) + "); convert it to OFF, STL, OBJ or PLY");
  }
  if (answer.empty() || !WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    throw InputError(by_assimp + "failed without an answer (exit status " + std::to_string(WEXITSTATUS(status)) + ")");
  }
  if (answer[0] == 'A') {
    throw InputError(by_assimp + "ran out of memory (more than " + std::to_string(options.assimp_memory_mib) +
                     " MiB, MeshLoadOptions::assimp_memory_mib)");
  }
  if (answer[0] == 'E') throw InputError(file + ": " + answer.substr(1, 300));
  std::uint64_t header[3];
  if (answer[0] != 'M' || answer.size() < 1 + sizeof header) throw InputError(by_assimp + "gave a malformed answer");
  std::memcpy(header, answer.data() + 1, sizeof header);
  const std::uint64_t vertices = header[0], triangles = header[1];
  if (vertices > (answer.size() / 24) || triangles > (answer.size() / 12) ||
      answer.size() != 1 + sizeof header + 24 * vertices + 12 * triangles) {
    throw InputError(by_assimp + "gave a malformed answer");
  }
  LoadedMesh loaded;
  loaded.mesh.vertices.resize(static_cast<Eigen::Index>(vertices), 3);
  loaded.mesh.triangles.resize(static_cast<Eigen::Index>(triangles), 3);
  std::memcpy(loaded.mesh.vertices.data(), answer.data() + 1 + sizeof header, 24 * vertices);
  std::memcpy(loaded.mesh.triangles.data(), answer.data() + 1 + sizeof header + 24 * vertices, 12 * triangles);
  std::string extension = lowercase(path.extension().string());
  if (!extension.empty()) extension.erase(0, 1);
  loaded.format = "assimp:" + extension;
  loaded.warnings.push_back(file + ": read by assimp, whose Debian build is single precision: coordinates are rounded to float");
  if (header[2] > 0) loaded.warnings.push_back(file + ": " + std::to_string(header[2]) + " point and line primitives ignored");
  if (triangles == 0) throw InputError(file + ": no polygons found");
  return loaded;
}

}  // namespace

LoadedMesh loadMesh(const std::filesystem::path& path, const MeshLoadOptions& options) {
  const std::string file = path.string();
  std::error_code error;
  if (!std::filesystem::exists(path, error)) throw InputError(file + ": no such file");
  const std::string extension = lowercase(path.extension().string());
  try {
    LoadedMesh loaded;
    if (extension == ".off" || extension == ".stl" || extension == ".obj" || extension == ".ply") {
      const std::string data = readFile(path);
      loaded = extension == ".off"   ? readOffData(data, file)
               : extension == ".stl" ? readStlData(data, file, options)
               : extension == ".obj" ? readObjData(data, file)
                                     : readPlyData(data, file);
    } else {
      loaded = readWithAssimp(path, options);
    }
    validateMesh(loaded.mesh, file);
    return loaded;
  } catch (const std::bad_alloc&) {
    std::uintmax_t size = std::filesystem::file_size(path, error);
    throw InputError(file + ": out of memory reading the mesh (" + (error ? std::string("?") : std::to_string(size)) +
                     " bytes)");
  } catch (const std::length_error&) {
    throw InputError(file + ": the mesh is too large to hold in memory");
  }
}

}  // namespace graspq
