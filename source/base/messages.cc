#include <pdfe/base/messages.h>

#include <iostream>
#include <vector>

namespace pdfe
{
  std::string
  first_message_over_ranks(const std::string &message, const MPI_Comm communicator)
  {
    int ranks = 1, rank = 0;
    MPI_Comm_size(communicator, &ranks);
    if (ranks == 1)
      return message;
    MPI_Comm_rank(communicator, &rank);
    const int mine  = message.empty() ? ranks : rank;
    int       first = ranks;
    MPI_Allreduce(&mine, &first, 1, MPI_INT, MPI_MIN, communicator);
    if (first == ranks)
      return "";
    std::string text   = message;
    auto        length = static_cast<unsigned long long>(text.size());
    MPI_Bcast(&length, 1, MPI_UNSIGNED_LONG_LONG, first, communicator);
    text.resize(length);
    MPI_Bcast(text.data(), static_cast<int>(length), MPI_CHAR, first, communicator);
    return text;
  }

  std::string
  one_line(const std::string &text)
  {
    std::vector<std::string> words(1);
    for (const char c : text)
      {
        const auto u = static_cast<unsigned char>(c);
        if (c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\v' || c == '\f')
          {
            if (!words.back().empty())
              words.emplace_back();
            continue;
          }
        words.back() += u < 32 || u == 127 ? '?' : c;
      }
    std::string line;
    for (const auto &word : words)
      if (!word.empty())
        line += (line.empty() ? "" : " ") +
                (word.size() <= max_word_length ?
                   word :
                   word.substr(0, max_word_length / 2) + "...(" + std::to_string(word.size()) + " characters)");
    if (line.size() > max_message_length)
      line = line.substr(0, max_message_length) + "... (cut: " + std::to_string(line.size()) + " characters)";
    return line;
  }

  std::string
  library_message(const dealii::ExceptionBase &e)
  {
    std::ostringstream info;
    e.print_info(info);
    return one_line(info.str());
  }

  StreamCapture::StreamCapture(std::ostream &stream_)
    : stream(stream_)
    , original(stream_.rdbuf(captured.rdbuf()))
  {}

  StreamCapture::~StreamCapture()
  {
    stream.rdbuf(original);
  }
} // namespace pdfe
