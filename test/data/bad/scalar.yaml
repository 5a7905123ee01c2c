just a sentence, not a mapping
