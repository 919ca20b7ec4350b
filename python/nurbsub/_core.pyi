# stub: filled in below
