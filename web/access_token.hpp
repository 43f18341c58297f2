// The dashboard's control token: every state-changing request must carry it as
// `Authorization: Bearer <token>`. Reading needs no token (anyone who reaches the bound address
// may watch the fleet).
#pragma once

#include <filesystem>
#include <string>
#include <string_view>

namespace aerie::web {

// 32 bytes from OpenSSL's RAND_bytes, as 64 lowercase hex digits.
// @throws std::runtime_error when the random generator fails.
std::string make_access_token();

// True when `authorization` (the header's whole value) is "Bearer " followed by exactly `token`.
// The token is compared in constant time; an empty token never matches.
bool bearer_matches(std::string_view authorization, std::string_view token);

// Writes `token` and a newline to `file` atomically with permission bits 0600.
// @throws std::runtime_error naming the file.
void write_access_token(const std::filesystem::path& file, const std::string& token);

}  // namespace aerie::web
