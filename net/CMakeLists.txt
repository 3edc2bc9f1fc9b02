# rhp::net — lockstep over ENet arrives with its issue; the folder is reserved
# by ARCHITECTURE.md and holds no target yet.
