# End-to-end: the `rhp` command as a user runs it.
