# Embedding samples arrive with the GPU renderer.
