"""Reading and writing: problem files, SI tables, ElastoDyn decks and polynomials, the paper's cases, output."""
