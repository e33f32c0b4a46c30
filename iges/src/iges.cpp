// IGES read and write (being written).
