"""The faces wing: composites of face scans and photographs, face space, landmarks, stimuli.

composite (in memory) and stream (bounded memory, or a Dask cluster) build an average face;
space builds a PCA face space, regions, traits and caricatures on it; photos averages
photographs; landmarks finds the points; synthetic and rendered make built-in test faces.
"""
