name: objdex
