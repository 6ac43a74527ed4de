# idl: see issues; filled in by later work
