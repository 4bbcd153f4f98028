#include "storage/database.hpp"

namespace pitwall::storage {

WriteTransaction::WriteTransaction(Database& db) : db_(db) {
  db_.beginWrite();
}

WriteTransaction::~WriteTransaction() {
  if (!done_) {
    try {
      db_.execute("ROLLBACK");
    } catch (...) {
      // A failed COMMIT may already have rolled back, or the connection is gone; nothing else
      // to undo.
    }
  }
}

void WriteTransaction::commit() {
  db_.execute("COMMIT");
  done_ = true;
}

}  // namespace pitwall::storage
