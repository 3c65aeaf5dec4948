"""The book's own machinery beside the chapters: display helpers and tools (not wristlib)."""
