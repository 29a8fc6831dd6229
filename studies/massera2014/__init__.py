"""Massera, Ferrauto, Gigliotta & Nolfi (2014): the FARSA paper's two iCub experiments."""
