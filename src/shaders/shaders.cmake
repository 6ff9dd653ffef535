# Every shader of every pass. Variants: MS=1 reads a multisampled visibility
# buffer (Vulkan forbids binding a 1-sample image to a 2DMS declaration).
