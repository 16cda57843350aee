"""Bifurcation branches at Type B points (S3/S4): local structure, branch graph, passage."""
