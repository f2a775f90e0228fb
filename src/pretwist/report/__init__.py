"""The report: the paper reproduced, the shipped blade analysed, the evidence, and the plots."""
